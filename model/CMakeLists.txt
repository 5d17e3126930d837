# The versioned action-model file (protobuf): save/load of analysis::ActionModel.
aspace_module(model DEPS aspace_base aspace_analysis aspace_proto)
