# Recordings and devices -> marker frames.
aspace_module(acquisition DEPS aspace_base aspace_analysis aspace_proto PkgConfig::LIBUSB Threads::Threads nlohmann_json::nlohmann_json)
# Built on their own, outside the unity batches: each has a file-local helper whose name another file
# of the module also uses (Dof, tokensOf, readHeader, metresPerUnit, lower, trimmed, Section, nowNs,
# libusbError).
set_source_files_properties(src/AsfSkeleton.cpp src/ForwardKinematics.cpp src/TrcReader.cpp src/GaitEvents.cpp
                            src/SubjectSplit.cpp src/natnet/NatNetEncoder.cpp src/natnet/NatNetServer.cpp
                            src/usb/UsbFrameSource.cpp src/usb/UsbTransferPump.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
