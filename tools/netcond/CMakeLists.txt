# rhp-netcond: the network conditioner for real processes, a UDP proxy that
# adds latency, jitter, loss, duplication and reordering (net/udp_conditioner.h).
add_executable(rhp_netcond main.cpp)
set_target_properties(rhp_netcond PROPERTIES OUTPUT_NAME rhp-netcond)
target_compile_options(rhp_netcond PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp_netcond PRIVATE rhp::net)
