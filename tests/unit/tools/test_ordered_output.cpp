// tools::OrderedOutput: items' outputs in input order, streamed, failed items taken back.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "common/ordered_output.hpp"
#include "csg_test.hpp"

using namespace csg::test;

TEST(OrderedOutput, ItemsComeOutInInputOrderAndFailedOnesAreDropped) {
  TempDir tmp;
  const fs::path out = tmp / "out.jsonl";
  {
    csg::tools::OrderedOutput o(out.string(), 4);
    o.append(2, "c1\n");  // later items wait for their turn
    o.append(0, "a1\n");  // the current item writes through
    o.append(1, "b1\n");
    o.finish(2, true);
    o.append(0, "a2\n");
    o.finish(0, true);  // 1 is current now
    o.append(1, "b2\n");
    o.finish(1, false);  // taken back: what it wrote through and what waited
    o.append(3, std::string(3 << 20, 'd'));
    o.finish(3, true);
    o.commit();
  }
  EXPECT_EQ(read_text(out), "a1\na2\nc1\n" + std::string(3 << 20, 'd'));
}

TEST(OrderedOutput, AFailedCurrentItemIsTruncatedAwayAlsoFromDisk) {
  TempDir tmp;
  const fs::path out = tmp / "out.txt";
  {
    csg::tools::OrderedOutput o(out.string(), 2);
    o.append(0, "kept\n");
    o.finish(0, true);
    o.append(1, std::string(3 << 20, 'x'));  // through the buffer onto disk
    o.finish(1, false);
    o.commit();
  }
  EXPECT_EQ(read_text(out), "kept\n");
}

TEST(OrderedOutput, ThreadsGiveTheSerialOrder) {
  TempDir tmp;
  const fs::path out = tmp / "out.txt";
  const std::size_t n = 64;
  {
    csg::tools::OrderedOutput o(out.string(), n);
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
      pool.emplace_back([&o, t, n] {
        for (std::size_t i = static_cast<std::size_t>(t); i < n; i += 4) {
          for (int k = 0; k < 3; ++k) o.append(i, std::to_string(i) + "." + std::to_string(k) + "\n");
          o.finish(i, i % 7 != 3);
        }
      });
    for (auto& th : pool) th.join();
    o.commit();
  }
  std::string want;
  for (std::size_t i = 0; i < n; ++i)
    if (i % 7 != 3)
      for (int k = 0; k < 3; ++k) want += std::to_string(i) + "." + std::to_string(k) + "\n";
  EXPECT_EQ(read_text(out), want);
}
