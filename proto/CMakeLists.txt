# Wire and file contracts. Generated code lands in the build tree as a library.
file(GLOB protos CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aspace/*.proto)
add_library(aspace_proto STATIC ${protos})
target_link_libraries(aspace_proto PUBLIC protobuf::libprotobuf)
target_include_directories(aspace_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
# protoc gives every generated file the same file-local tables (schemas, file_default_instances).
set_target_properties(aspace_proto PROPERTIES UNITY_BUILD OFF)
protobuf_generate(TARGET aspace_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
# Python bindings for the example subscribers and for tests written in Python, in python/aspace/.
# protoc does not create its --python_out folder and only Ninja creates the folders of a custom
# command's outputs, so make it here for every generator (Unix Makefiles failed without it).
set(python_out ${CMAKE_CURRENT_BINARY_DIR}/python)
file(MAKE_DIRECTORY ${python_out})
protobuf_generate(TARGET aspace_proto LANGUAGE python IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${python_out} OUT_VAR python_modules)

# Installed: the contracts and their Python modules, laid out as in the build tree, so that
# PYTHONPATH=<prefix>/share/aspace/python makes `from aspace import wire_pb2` work.
install(FILES ${protos} DESTINATION ${CMAKE_INSTALL_DATADIR}/aspace/proto/aspace)
install(FILES ${python_modules} DESTINATION ${CMAKE_INSTALL_DATADIR}/aspace/python/aspace)

# The .proto files and the Python modules embedded in the binary (`aspace proto`): a client gets
# them from the command, with no protoc and no build tree.
set(contract_entries "")
foreach(p ${protos})
  get_filename_component(n ${p} NAME)
  list(APPEND contract_entries "proto|aspace/${n}|${p}")
endforeach()
foreach(p ${python_modules})
  get_filename_component(n ${p} NAME)
  list(APPEND contract_entries "python|aspace/${n}|${p}")
endforeach()
set(contract_cpp ${CMAKE_CURRENT_BINARY_DIR}/ContractFiles.cpp)
add_custom_command(OUTPUT ${contract_cpp}
                   COMMAND ${CMAKE_COMMAND} -DOUT=${contract_cpp} "-DENTRIES=${contract_entries}"
                           -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
                   DEPENDS ${protos} ${python_modules} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
                   COMMENT "Embedding the contracts and their Python modules" VERBATIM)
add_library(aspace_contract_files STATIC ${contract_cpp})
target_include_directories(aspace_contract_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
