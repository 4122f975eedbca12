"""A small arithmetic grammar for user formulas such as ``0.1*(1 + 0.05*cos(8*phi))``: parsed, never ``eval``-ed.

Grammar (the usual precedence; ``^`` and ``**`` are powers, right-associative, binding tighter than a unary
minus on their left: ``-x^2`` is ``-(x^2)``)::

    sum     := product (("+" | "-") product)*
    product := unary (("*" | "/") unary)*
    unary   := ("+" | "-") unary | power
    power   := atom (("^" | "**") unary)?
    atom    := NUMBER | NAME | NAME "(" sum ("," sum)* ")" | "(" sum ")"

Names are the given variables, the constants ``pi`` and ``e``, and the functions of :data:`FUNCTIONS`.  A bad
formula raises :class:`ExpressionError` naming the position (1-based column) and the offending token.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np

CONSTANTS = {"pi": math.pi, "e": math.e}
#: name -> (NumPy function, number of arguments)
FUNCTIONS = {
    "sin": (np.sin, 1),
    "cos": (np.cos, 1),
    "tan": (np.tan, 1),
    "asin": (np.arcsin, 1),
    "acos": (np.arccos, 1),
    "atan": (np.arctan, 1),
    "sinh": (np.sinh, 1),
    "cosh": (np.cosh, 1),
    "tanh": (np.tanh, 1),
    "exp": (np.exp, 1),
    "log": (np.log, 1),
    "sqrt": (np.sqrt, 1),
    "abs": (np.abs, 1),
    "sign": (np.sign, 1),
    "floor": (np.floor, 1),
    "min": (np.minimum, 2),
    "max": (np.maximum, 2),
    "atan2": (np.arctan2, 2),
}
_BINARY = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "^": np.power, "**": np.power}
_TOKEN = re.compile(
    r"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_]\w*)|(?P<op>\*\*|[-+*/^(),]))"
)


class ExpressionError(ValueError):
    """A formula that does not parse, or names something unknown; the message gives the column."""


@dataclass(frozen=True)
class _Token:
    kind: str  # number, name, op, end
    text: str
    column: int  # 1-based


def _tokens(text: str, what: str) -> list[_Token]:
    out, pos = [], 0
    while True:
        while pos < len(text) and text[pos].isspace():
            pos += 1
        if pos == len(text):
            out.append(_Token("end", "", pos + 1))
            return out
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ExpressionError(f"{what}: unexpected character {text[pos]!r} at column {pos + 1} of {text!r}")
        kind = m.lastgroup
        out.append(_Token(kind, m.group(kind), m.start(kind) + 1))
        pos = m.end()


class _Parser:
    def __init__(self, text: str, variables: tuple[str, ...], what: str):
        self.text, self.variables, self.what = text, variables, what
        self.tokens = _tokens(text, what)
        self.i = 0

    def error(self, token: _Token, expected: str):
        found = "the end" if token.kind == "end" else f"{token.text!r}"
        raise ExpressionError(
            f"{self.what}: expected {expected} at column {token.column} of {self.text!r}, found {found}"
        )

    @property
    def peek(self) -> _Token:
        return self.tokens[self.i]

    def take(self) -> _Token:
        token = self.tokens[self.i]
        self.i += 1
        return token

    def expect(self, text: str):
        token = self.take()
        if token.text != text or token.kind != "op":
            self.error(token, repr(text))

    def parse(self) -> Callable:
        node = self.sum()
        if self.peek.kind != "end":
            self.error(self.peek, "an operator or the end")
        return node

    def sum(self):
        node = self.product()
        while self.peek.kind == "op" and self.peek.text in "+-":
            op = _BINARY[self.take().text]
            node = _binary(op, node, self.product())
        return node

    def product(self):
        node = self.unary()
        while self.peek.kind == "op" and self.peek.text in ("*", "/"):
            op = _BINARY[self.take().text]
            node = _binary(op, node, self.unary())
        return node

    def unary(self):
        if self.peek.kind == "op" and self.peek.text in "+-":
            negative = self.take().text == "-"
            inner = self.unary()
            return (lambda env: -inner(env)) if negative else inner
        return self.power()

    def power(self):
        node = self.atom()
        if self.peek.kind == "op" and self.peek.text in ("^", "**"):
            self.take()
            node = _binary(np.power, node, self.unary())
        return node

    def atom(self):
        token = self.take()
        if token.kind == "number":
            value = float(token.text)
            return lambda env: value
        if token.kind == "op" and token.text == "(":
            node = self.sum()
            self.expect(")")
            return node
        if token.kind != "name":
            self.error(token, "a number, a name or '('")
        name = token.text
        if name in FUNCTIONS:
            function, n_args = FUNCTIONS[name]
            self.expect("(")
            args = [self.sum()]
            while self.peek.kind == "op" and self.peek.text == ",":
                self.take()
                args.append(self.sum())
            closing = self.peek
            self.expect(")")
            if len(args) != n_args:
                raise ExpressionError(
                    f"{self.what}: {name}() takes {n_args} argument{'s' if n_args > 1 else ''}, got {len(args)} "
                    f"(column {token.column}..{closing.column} of {self.text!r})"
                )
            return lambda env: function(*(a(env) for a in args))
        if name in self.variables:
            return lambda env: env[name]
        if name in CONSTANTS:
            value = CONSTANTS[name]
            return lambda env: value
        known = ", ".join([*self.variables, *CONSTANTS, *(f"{f}()" for f in FUNCTIONS)])
        raise ExpressionError(
            f"{self.what}: unknown name {name!r} at column {token.column} of {self.text!r}; known: {known}"
        )


def parameter_names(text: str, variables: tuple[str, ...] = ("phi",), what: str = "expression") -> tuple[str, ...]:
    """The names of a formula that are not ``variables``, constants or functions (its free parameters, such as
    ``a`` and ``b`` in ``a*(1 + b*cos(8*phi))``), in order of first appearance."""
    tokens = _tokens(text, what) if isinstance(text, str) else []
    names = []
    for token, following in zip(tokens, tokens[1:]):
        called = following.kind == "op" and following.text == "("
        if token.kind == "name" and not called and token.text not in (*variables, *CONSTANTS, *FUNCTIONS):
            names.append(token.text)
    return tuple(dict.fromkeys(names))


def _binary(op, left, right):
    return lambda env: op(left(env), right(env))


def parse(text: str, variables: tuple[str, ...] = ("phi",), what: str = "expression") -> Callable:
    """The formula as a function of keyword arrays (``f(phi=array)``), evaluated with NumPy broadcasting.

    ``what`` names the formula in error messages (e.g. ``"--r"``).
    """
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError(f"{what} = {text!r}: must be a non-empty formula in {', '.join(variables)}")
    node = _Parser(text, tuple(variables), what).parse()

    def evaluate(**values):
        with np.errstate(all="ignore"):  # a NaN or inf result is the caller's to judge, with its context
            return np.asarray(node(values), dtype=np.float64)

    return evaluate
