# rhp::net — lockstep over ENet: wire codec, transports (ENet, in-process
# loopback, fault-injecting conditioner), host, client, room security, replay log.
# It carries command bytes it does not interpret (ARCHITECTURE.md).
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(Threads REQUIRED)  # the UDP conditioner's proxy thread

rhp_module(net
  SOURCES transport.cpp wire.cpp loopback.cpp lockstep.cpp enet_transport.cpp
          room_crypto.cpp admission.cpp
          conditioner.cpp udp_conditioner.cpp
          replay_log.cpp
  DEPS rhp::core
  PRIVATE_DEPS PkgConfig::ENET PkgConfig::SODIUM Threads::Threads)
