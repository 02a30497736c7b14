add_executable(placement_bench placement_bench.cc)
target_link_libraries(placement_bench PRIVATE vantage::core benchmark::benchmark vantage_options)
add_executable(scheduler_bench scheduler_bench.cc)
target_link_libraries(scheduler_bench PRIVATE vantage::core benchmark::benchmark vantage_options)
