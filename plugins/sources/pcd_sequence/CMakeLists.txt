# pcd_sequence: the source that replays PCD files, with its own fast PCD reader (no PCL I/O).
# Its trajectory reader (TUM order, lepp3 params.txt) is the static library plexus_pose_file,
# which pose_stream links too.
add_library(plexus_pose_file STATIC pose_file.cpp)
target_link_libraries(plexus_pose_file PUBLIC plexus::plexus)
target_include_directories(plexus_pose_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(plexus_pose_file PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

plexus_add_plugin(NAME pcd_sequence SOURCES pcd_reader.cpp pcd_sequence.cpp
                  LIBRARIES plexus_pose_file)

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
