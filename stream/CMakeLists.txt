# ZeroMQ transport and the online stage.
aspace_module(stream DEPS aspace_base aspace_analysis aspace_acquisition aspace_proto PkgConfig::ZMQ Threads::Threads)
