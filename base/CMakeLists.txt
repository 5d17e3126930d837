# Building blocks with no domain knowledge: bounded reading of regular files, CRC-32C, UTF-8 checks.
aspace_module(base)
