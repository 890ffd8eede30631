// Our ORB matcher against OpenCV's brute force (cv::BFMatcher, NORM_HAMMING, k = 2) on the same
// descriptors: the nearest reference, its distance and the second distance, ties included.

#include "orb_matcher.hpp"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include <cstring>
#include <random>

namespace {

using apscr::localization::detail::hasPopcnt;
using apscr::localization::detail::Knn2;
using apscr::localization::detail::nearestTwo;
using apscr::localization::detail::OrbBits;

cv::Mat asMat(const std::vector<OrbBits>& d) {
  cv::Mat m(static_cast<int>(d.size()), 32, CV_8U);
  for (std::size_t i = 0; i < d.size(); ++i) std::memcpy(m.ptr(static_cast<int>(i)), &d[i], 32);
  return m;
}

std::vector<OrbBits> randomBits(std::size_t n, std::mt19937_64& rng) {
  std::vector<OrbBits> out(n);
  for (OrbBits& b : out) {
    for (std::uint64_t& w : b.w) w = rng();
  }
  return out;
}

// Both of our variants (the POPCNT one where this processor has it) against OpenCV's.
void expectOpenCvs(const std::vector<OrbBits>& cur, const std::vector<OrbBits>& ref) {
  std::vector<std::vector<cv::DMatch>> theirs;
  if (!ref.empty()) cv::BFMatcher(cv::NORM_HAMMING).knnMatch(asMat(cur), asMat(ref), theirs, 2);
  std::vector<bool> variants{false};
  if (hasPopcnt()) variants.push_back(true);
  for (const bool popcnt : variants) {
    std::vector<Knn2> ours;
    nearestTwo(cur, ref, ours, popcnt);
    ASSERT_EQ(ours.size(), cur.size());
    for (std::size_t q = 0; q < cur.size(); ++q) {
      if (ref.empty()) {
        EXPECT_EQ(ours[q].best, -1);
        continue;
      }
      ASSERT_FALSE(theirs[q].empty());
      EXPECT_EQ(ours[q].best, theirs[q][0].trainIdx) << "feature " << q << " popcnt " << popcnt;
      EXPECT_EQ(ours[q].best_distance, static_cast<int>(theirs[q][0].distance)) << q;
      if (theirs[q].size() == 2) {
        EXPECT_EQ(ours[q].second_distance, static_cast<int>(theirs[q][1].distance)) << q;
      } else {
        EXPECT_EQ(ours[q].second_distance, std::numeric_limits<int>::max()) << q;
      }
    }
  }
}

TEST(OrbMatcher, GivesOpenCvsNearestTwoOnRandomDescriptors) {
  std::mt19937_64 rng(11);
  const std::vector<OrbBits> ref = randomBits(300, rng);
  std::vector<OrbBits> cur = randomBits(200, rng);
  // Some near copies of reference descriptors (a few bits flipped), as real matches are.
  for (std::size_t i = 0; i < 50; ++i) {
    cur[i] = ref[i * 5];
    cur[i].w[i % 4] ^= (1ULL << (i % 64)) | (1ULL << ((i * 7) % 64));
  }
  expectOpenCvs(cur, ref);
}

TEST(OrbMatcher, OnATieTheFirstStaysBestAsInOpenCv) {
  std::mt19937_64 rng(12);
  std::vector<OrbBits> ref = randomBits(40, rng);
  ref[30] = ref[10];  // the same descriptor twice: equal distances for every query
  ref[31] = ref[10];
  std::vector<OrbBits> cur = randomBits(20, rng);
  cur[0] = ref[10];
  cur[1] = ref[10];
  cur[1].w[0] ^= 1;
  expectOpenCvs(cur, ref);
  std::vector<Knn2> ours;
  nearestTwo(cur, ref, ours, false);
  EXPECT_EQ(ours[0].best, 10);
  EXPECT_EQ(ours[0].best_distance, 0);
  EXPECT_EQ(ours[0].second_distance, 0);  // its twin: Lowe's ratio test refuses such a match
}

TEST(OrbMatcher, OneReferenceGivesNoSecondAndNoneGivesNothing) {
  std::mt19937_64 rng(13);
  const std::vector<OrbBits> cur = randomBits(5, rng);
  expectOpenCvs(cur, randomBits(1, rng));
  expectOpenCvs(cur, {});
  std::vector<Knn2> ours{Knn2{3, 1, 2}};
  nearestTwo({}, randomBits(3, rng), ours, false);
  EXPECT_TRUE(ours.empty());
}

}  // namespace
