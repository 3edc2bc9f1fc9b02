// Tests of VmcListener against a real OSC client (liblo's oscsend) and raw UDP
// sends over loopback. Waits are bounded polls, never timing assertions.
#include "game/app/vmc_listener.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

namespace rhp::app {
namespace {

using ::testing::HasSubstr;

constexpr const char* kOscsend = "/usr/bin/oscsend";
// Up to 5 s in 10 ms steps: generous for a loaded machine, quick when all is well.
constexpr int kMaxWaitSteps = 500;

std::unique_ptr<VmcListener> open_listener(std::size_t capacity = kMaxQueuedDatagrams) {
  auto listener = VmcListener::open(0, "127.0.0.1", capacity);
  EXPECT_TRUE(listener.ok()) << (listener.ok() ? "" : listener.error().message);
  return listener.ok() ? std::move(listener).value() : nullptr;
}

// Polls until `frames` has at least `count` frames (or the wait runs out).
void poll_until(VmcListener& listener, std::vector<body::BodyFrame>& frames, std::size_t count) {
  for (int i = 0; i < kMaxWaitSteps && frames.size() < count; ++i) {
    ASSERT_TRUE(listener.poll(frames).ok());
    if (frames.size() < count) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void send_udp(int port, const std::string& bytes) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const ssize_t sent =
      ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  ::close(fd);
  ASSERT_EQ(sent, static_cast<ssize_t>(bytes.size()));
}

TEST(VmcListener, ReceivesABoneFromOscsend) {
  if (!std::filesystem::exists(kOscsend))
    GTEST_SKIP() << "oscsend missing (tools/setup installs liblo-tools)";
  auto listener = open_listener();
  ASSERT_NE(listener, nullptr);
  ASSERT_GT(listener->port(), 0);
  EXPECT_EQ(listener->name(), "vmc: udp " + std::to_string(listener->port()));

  // 127.0.0.1 rather than localhost: liblo may resolve localhost to ::1 first.
  const std::string command = std::string(kOscsend) + " 127.0.0.1 " + std::to_string(listener->port()) +
                              " /VMC/Ext/Bone/Pos sfffffff Head 0.2 0.1 0 0 0 0 1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  std::vector<body::BodyFrame> frames;
  poll_until(*listener, frames, 1);
  ASSERT_EQ(frames.size(), 1u);
  // Unity +X (the sender's right) is the site frame's −X.
  const auto& head = frames[0][body::Joint::head];
  EXPECT_NEAR(head.position.x, -0.2f, 1e-6f);
  EXPECT_NEAR(head.position.y, 0.1f, 1e-6f);
  EXPECT_NEAR(head.position.z, 0.0f, 1e-6f);
  EXPECT_EQ(head.confidence, 1.0f);
  EXPECT_EQ(frames[0].facing_confidence, 1.0f);
  EXPECT_EQ(listener->counters().frames, 1u);
}

TEST(VmcListener, MalformedDatagramIsCountedAndPollingGoesOn) {
  auto listener = open_listener();
  ASSERT_NE(listener, nullptr);
  send_udp(listener->port(), "garbage!");
  std::vector<body::BodyFrame> frames;
  for (int i = 0; i < kMaxWaitSteps && listener->counters().datagrams < 1; ++i) {
    ASSERT_TRUE(listener->poll(frames).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(listener->counters().malformed, 1u);
  EXPECT_TRUE(frames.empty());
}

TEST(VmcListener, FullQueueDropsTheOldest) {
  auto listener = open_listener(2);
  ASSERT_NE(listener, nullptr);
  // Three datagrams, polled only after all three arrived: the first is dropped.
  for (const char* datagram : {"first...", "second..", "third..."}) send_udp(listener->port(), datagram);
  for (int i = 0; i < kMaxWaitSteps && listener->received() < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(listener->received(), 3u);
  EXPECT_EQ(listener->dropped(), 1u);
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(listener->poll(frames).ok());
  EXPECT_EQ(listener->counters().datagrams, 2u);
}

TEST(VmcListener, BindFailureNamesThePortAndErrno) {
  auto first = open_listener();
  ASSERT_NE(first, nullptr);
  auto second = VmcListener::open(first->port());
  ASSERT_FALSE(second.ok());
  EXPECT_THAT(second.error().message, HasSubstr("vmc: udp 127.0.0.1:" + std::to_string(first->port())));
  EXPECT_THAT(second.error().message, HasSubstr("cannot bind: Address already in use"));
}

TEST(VmcListener, RefusesBadAddressesAndPorts) {
  auto bad_address = VmcListener::open(0, "localhost");
  ASSERT_FALSE(bad_address.ok());
  EXPECT_THAT(bad_address.error().message, HasSubstr("bind address 'localhost' is not an IPv4 address"));
  auto bad_port = VmcListener::open(70000);
  ASSERT_FALSE(bad_port.ok());
  EXPECT_THAT(bad_port.error().message, HasSubstr("vmc: udp 127.0.0.1:70000: port must be"));
}

}  // namespace
}  // namespace rhp::app
