# imu_csv: recorded IMU samples (gyro, accelerometer) replayed as batches per tick (seed 003).
plexus_add_plugin(NAME imu_csv SOURCES imu_csv.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME imu_csv_test SOURCES imu_csv_test.cpp)
endif()
