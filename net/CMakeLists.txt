# rhp::net — lockstep over ENet: wire codec, transports (ENet, in-process
# loopback, fault-injecting conditioner), host, client, room security, replay log.
# It carries command bytes it does not interpret (ARCHITECTURE.md).
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

rhp_module(net
  SOURCES transport.cpp wire.cpp loopback.cpp lockstep.cpp
          replay_log.cpp
  DEPS rhp::core
  PRIVATE_DEPS PkgConfig::ENET PkgConfig::SODIUM)
