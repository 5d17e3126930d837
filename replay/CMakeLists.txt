# Session recording, replay and export.
aspace_module(replay DEPS aspace_base aspace_stream aspace_acquisition aspace_proto)
# Built on their own, outside the unity batches: file-local helpers whose names another file of the
# module also uses (Crc32, F, MonotonicClock, forEachMessage).
set_source_files_properties(src/McapWriter.cpp src/SessionFile.cpp src/SessionReplayer.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
