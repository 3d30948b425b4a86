# pcd_sequence: the source that replays PCD files, with its own fast PCD reader (no PCL I/O).
plexus_add_plugin(NAME pcd_sequence
  SOURCES pcd_reader.cpp pose_file.cpp pcd_sequence.cpp)

# The test and the benchmark compare the reader with pcl::io::loadPCDFile (the test also fits
# the lola platform plane with pcl_sample_consensus). ${PCL_IO_LIBRARY} is
# the bare libpcl_io.so: the imported target pcl_io drags in VTK, whose CMake package is broken
# here (VTK::mpi needs MPI::MPI_C), and no VTK code is used.
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME pcd_sequence_test SOURCES pcd_sequence_test.cpp
    LIBRARIES plexus_pcd_sequence_objects ${PCL_IO_LIBRARY} pcl_sample_consensus)
endif()

plexus_add_bench(NAME pcd_reader_bench SOURCES pcd_reader_bench.cpp
  LIBRARIES plexus_pcd_sequence_objects ${PCL_IO_LIBRARY})
