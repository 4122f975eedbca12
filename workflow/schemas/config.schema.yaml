$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the RFT wheel-study workflow (Slonaker 2015 reproduction).
type: object
additionalProperties: false
properties:
  threads_per_job:
    type: integer
    minimum: 1
    default: 1
    description: Numba threads per simulation job.
required: []
