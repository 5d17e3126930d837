# Pure computation on Eigen types: no files, sockets, clocks or threads.
aspace_module(analysis DEPS Eigen3::Eigen)
