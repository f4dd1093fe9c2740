// The sliver removal's hash map in one array (mesher/flat_map.hpp): against
// std::unordered_map under random inserts, overwrites and erases, with keys
// that collide on purpose (few distinct hashes), so that the backward-shift
// deletion has long probe runs across the array's end to mend.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <unordered_map>

#include "mesher/flat_map.hpp"

namespace geotet {
namespace {

struct FewHashes {  // 8 distinct hashes, one of them at the array's last slots
  std::uint64_t operator()(std::uint64_t key) const { return (key % 8) * 0x1FFFull + 0xFFFFFFull; }
};
struct Mixed {
  std::uint64_t operator()(std::uint64_t key) const { return detail::mix64(key); }
};

template <class Hash>
void check_against_standard_map(unsigned seed) {
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  detail::FlatMap<std::uint64_t, int, Hash> flat(kEmpty);
  std::unordered_map<std::uint64_t, int> expected;
  std::mt19937_64 random(seed);
  for (int step = 0; step < 20000; ++step) {
    const std::uint64_t key = random() % 600;
    switch (random() % 3) {
      case 0:
      case 1: {
        const int value = static_cast<int>(random() % 1000);
        flat.insert(key, value);
        expected[key] = value;
        break;
      }
      default: ASSERT_EQ(flat.erase(key), expected.erase(key) == 1) << "step " << step << ", key " << key;
    }
    ASSERT_EQ(flat.size(), expected.size()) << "step " << step;
  }
  for (std::uint64_t key = 0; key < 600; ++key) {
    const auto it = expected.find(key);
    const int* found = flat.find(key);
    ASSERT_EQ(found != nullptr, it != expected.end()) << "key " << key;
    if (found) EXPECT_EQ(*found, it->second) << "key " << key;
  }
}

TEST(FlatMap, AgreesWithTheStandardMapUnderInsertsAndErases) {
  for (unsigned seed = 1; seed <= 4; ++seed) check_against_standard_map<Mixed>(seed);
}

TEST(FlatMap, AgreesWhenKeysCollideAndProbesWrapAround) {
  for (unsigned seed = 1; seed <= 4; ++seed) check_against_standard_map<FewHashes>(seed);
}

TEST(FlatMap, ReserveKeepsEveryElement) {
  detail::FlatMap<std::uint64_t, int, Mixed> flat(~std::uint64_t{0});
  for (std::uint64_t key = 0; key < 100; ++key) flat.insert(key, static_cast<int>(key) * 3);
  flat.reserve(5000);
  ASSERT_EQ(flat.size(), 100u);
  for (std::uint64_t key = 0; key < 100; ++key) {
    ASSERT_NE(flat.find(key), nullptr);
    EXPECT_EQ(*flat.find(key), static_cast<int>(key) * 3);
  }
  EXPECT_FALSE(flat.contains(100));
}

}  // namespace
}  // namespace geotet
