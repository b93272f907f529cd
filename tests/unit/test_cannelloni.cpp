#include <gtest/gtest.h>

#include "vil/can/cannelloni.hpp"

using namespace vil::can;

TEST(Cannelloni, RoundTripsStandardAndExtendedFrames) {
  CanFrame a;
  a.id = 0x100;
  a.dlc = 8;
  a.data = {1, 2, 3, 4, 5, 6, 7, 8};
  CanFrame b;
  b.id = 0x1ABCDE;
  b.extended = true;
  b.dlc = 3;
  b.data = {9, 8, 7};
  const CanFrame frames[] = {a, b};
  std::vector<std::uint8_t> bytes;
  encode_cannelloni(frames, 2, 42, bytes);
  ASSERT_EQ(bytes.size(), 5u + (5 + 8) + (5 + 3));
  EXPECT_EQ(bytes[0], 2);          // version
  EXPECT_EQ(bytes[1], 0);          // DATA
  EXPECT_EQ(bytes[2], 42);         // sequence
  EXPECT_EQ(bytes[4], 2);          // count, big-endian
  EXPECT_EQ(bytes[5 + 13], 0x80);  // second frame's id carries the EFF flag in its top byte
  std::string error;
  const auto packet = decode_cannelloni(bytes.data(), bytes.size(), &error);
  ASSERT_TRUE(packet) << error;
  ASSERT_EQ(packet->frames.size(), 2u);
  EXPECT_EQ(packet->sequence, 42);
  EXPECT_EQ(packet->frames[0].id, 0x100u);
  EXPECT_EQ(packet->frames[0].data, a.data);
  EXPECT_TRUE(packet->frames[1].extended);
  EXPECT_EQ(packet->frames[1].id, 0x1ABCDEu);
  EXPECT_EQ(packet->frames[1].dlc, 3);
}

TEST(Cannelloni, MalformedPacketsAreRejectedWithTheReason) {
  CanFrame a;
  a.id = 0x200;
  a.dlc = 8;
  std::vector<std::uint8_t> good;
  encode_cannelloni(&a, 1, 0, good);
  std::string error;
  auto bad = good;
  bad[0] = 1;
  EXPECT_FALSE(decode_cannelloni(bad.data(), bad.size(), &error));
  EXPECT_NE(error.find("version"), std::string::npos);
  bad = good;
  bad[1] = 1;
  EXPECT_FALSE(decode_cannelloni(bad.data(), bad.size(), &error));
  EXPECT_NE(error.find("op code"), std::string::npos);
  EXPECT_FALSE(decode_cannelloni(good.data(), good.size() - 1, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos);
  bad = good;
  bad[9] = 12;
  EXPECT_FALSE(decode_cannelloni(bad.data(), bad.size(), &error));
  EXPECT_NE(error.find("> 8"), std::string::npos) << error;
  bad = good;
  bad.push_back(0);
  EXPECT_FALSE(decode_cannelloni(bad.data(), bad.size(), &error));
  EXPECT_NE(error.find("trailing"), std::string::npos);
  EXPECT_FALSE(decode_cannelloni(good.data(), 3, &error));
}
