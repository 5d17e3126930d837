# Recordings and devices -> marker frames.
aspace_module(acquisition DEPS aspace_base aspace_analysis aspace_proto PkgConfig::LIBUSB Threads::Threads nlohmann_json::nlohmann_json)
