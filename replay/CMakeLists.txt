# Session recording, replay and export.
aspace_module(replay DEPS aspace_base aspace_stream aspace_acquisition aspace_proto)
