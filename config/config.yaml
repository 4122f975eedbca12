# Defaults reproduce the thesis; see config/README.md for every key.
threads_per_job: 1
