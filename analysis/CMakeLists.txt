# Pure computation on Eigen types: no files, sockets, clocks or threads.
aspace_module(analysis DEPS Eigen3::Eigen)
# The belief kernels are written as plain loops for the compiler to vectorise; -O2's cheap cost
# model leaves loops with a remainder (100 phase bins) scalar.
set_source_files_properties(src/PhaseBeliefKernels.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-O3;-ffp-contract=off>")
# The permutation test's Welch loop likewise (issue 18's cost): -O3 vectorises it; without contraction
# the results are those of the plain loop, bit for bit.
set_source_files_properties(src/CurvePermutationTest.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-O3;-ffp-contract=off>")
# Built on their own, outside the unity batches: each has a file-local helper or constant whose name
# another file of the module also uses (kNaN, kTwoPi, wrap01, nan_value, J, SplitMix).
set_source_files_properties(src/MarkerSetCatalog.cpp src/TrialBootstrap.cpp src/PhaseAccuracy.cpp src/PostureExtractor.cpp
                            src/PhaseTrackerTables.cpp src/StrikePhaseEstimator.cpp src/PlugInGait.cpp
                            src/SkeletonKinematics.cpp src/PhaseReference.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
