# rhp-netcond: the network conditioner for real processes, a UDP proxy that
# adds latency, jitter, loss, duplication and reordering (net/udp_conditioner.h).
add_executable(rhp_netcond main.cpp)
set_target_properties(rhp_netcond PROPERTIES OUTPUT_NAME rhp-netcond)
target_compile_options(rhp_netcond PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp_netcond PRIVATE rhp::net)

if(RHP_BUILD_TESTS)
  # The command line's contract: usage errors exit 2, --help exits 0.
  add_test(NAME netcond.usage_error
           COMMAND sh -c "$<TARGET_FILE:rhp_netcond> --listen 0 --to 127.0.0.1:7000 --faults loss=5; test $? -eq 2")
  add_test(NAME netcond.help COMMAND rhp_netcond --help)
endif()
