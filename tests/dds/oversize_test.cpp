// common/dds/oversize.*: the Fast DDS 2.9 log entry of a size drop is recognised (and
// nothing else), and payload sizes are made far enough apart to name one reader.
#include <gtest/gtest.h>

#include "dds/oversize.hpp"

namespace sd = swarm::dds;

TEST(Oversize, RecognisesFastDdsSizeDrop) {
  // The text Fast DDS 2.9 logs (ReaderHistory::can_change_be_added_nts), as seen in
  // integration.abuse.bounded.
  const std::string msg = "Change payload size of '10000000' bytes is larger than the history payload size of "
                          "'10219' bytes and cannot be resized.";
  EXPECT_EQ(sd::oversize_drop_payload("RTPS_READER_HISTORY", msg), 10219u);
  EXPECT_EQ(sd::oversize_drop_payload("RTPS_WRITER_HISTORY", msg), 0u);
  EXPECT_EQ(sd::oversize_drop_payload("RTPS_READER_HISTORY", "Change payload size of '1' bytes"), 0u);
  EXPECT_EQ(sd::oversize_drop_payload("RTPS_READER_HISTORY",
                                      "is larger than the history payload size of 'x' bytes"), 0u);
  EXPECT_EQ(sd::oversize_drop_payload("RTPS_READER_HISTORY",
                                      "is larger than the history payload size of '99999999999' bytes"), 0u);
}

TEST(Oversize, PayloadSizesAreEightBytesApart) {
  const auto a = sd::unique_payload_size(5000);
  EXPECT_GE(a, 5000u);
  const auto b = sd::unique_payload_size(5000), c = sd::unique_payload_size(5003), d = sd::unique_payload_size(4995);
  for (auto [x, y] : {std::pair{a, b}, {a, c}, {a, d}, {b, c}, {b, d}, {c, d}})
    EXPECT_GE(x > y ? x - y : y - x, 8u) << x << " " << y;
  EXPECT_EQ(b, a + 8);  // the next free slot above
}
