// rostest node: the online raw-label accuracy of the PlaceClassifier nodelet on a played bag equals the offline
// `evaluate --bag` figure for the same bag and model, and every received label equals the offline label of its scan.
//
// Pairs /place with /ground_truth/place by header stamp (both carry the stamp of the scan). Scans lost at the start
// of playback (published before the pipeline subscribed) are allowed: the accuracy is taken over the m scans
// received out of the N expected, and over a subset the accuracy can move away from the full-bag figure by at most
// (N - m) / N (all lost scans right, or all wrong), so the bound is tolerance + (N - m) / N, with tolerance covering
// the rounding of the expected figure (given to 4 decimals: 0.00005).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/core/class_map.h>
#include <semantic_places/core/place_classifier.h>
#include <semantic_places/ros/bag_reader.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace
{
/// Stamp key in milliseconds: the bag's scans are 100 ms apart.
int64_t stampKey(double seconds)
{
  return std::llround(seconds * 1000.0);
}

std::string labelName(const semantic_places::PlaceClassification& msg, int label)
{
  if (label < 0 || static_cast<std::size_t>(label) >= msg.class_names.size())
  {
    return semantic_places::UNLABELLED_CLASS;
  }
  return msg.class_names[static_cast<std::size_t>(label)];
}

class Collector
{
public:
  void place(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    places_[stampKey(msg->header.stamp.toSec())] = msg;
  }
  void truth(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    truths_[stampKey(msg->header.stamp.toSec())] = labelName(*msg, msg->raw_label);
  }
  std::map<int64_t, semantic_places::PlaceClassification::ConstPtr> places_;
  std::map<int64_t, std::string> truths_;
  /// The classifier's processing diagnostics: (inputs, mean ms) per report, and the largest max ms.
  std::vector<std::pair<double, double>> processing_;
  double processing_max_ms_ = 0.0;

  void diagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    for (const auto& status : msg->status)
    {
      if (status.name.find("place_classifier") == std::string::npos ||
          status.name.find("processing") == std::string::npos)
      {
        continue;
      }
      double inputs = 0.0;
      double mean = 0.0;
      for (const auto& kv : status.values)
      {
        if (kv.key == "inputs since last report")
        {
          inputs = std::stod(kv.value);
        }
        else if (kv.key == "mean processing time (ms)")
        {
          mean = std::stod(kv.value);
        }
        else if (kv.key == "max processing time (ms)")
        {
          processing_max_ms_ = std::max(processing_max_ms_, std::stod(kv.value));
        }
      }
      processing_.emplace_back(inputs, mean);
    }
  }
};

TEST(PlaceClassifierOnBag, OnlineAccuracyEqualsOffline)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double expected_accuracy = 0.0;
  double tolerance = 0.00005;
  int expected_scans = 0;
  double min_received_fraction = 0.9;
  double timeout = 90.0;
  std::string class_map_text;
  std::string bag_path;
  std::string model_path;
  ASSERT_TRUE(pnh.getParam("expected_accuracy", expected_accuracy)) << "~expected_accuracy is required";
  ASSERT_TRUE(pnh.getParam("expected_scans", expected_scans)) << "~expected_scans is required";
  pnh.param("tolerance", tolerance, tolerance);
  pnh.param("min_received_fraction", min_received_fraction, min_received_fraction);
  pnh.param("timeout", timeout, timeout);
  pnh.param<std::string>("class_map", class_map_text, "");
  pnh.param<std::string>("bag", bag_path, "");
  pnh.param<std::string>("model", model_path, "");
  ASSERT_GT(expected_scans, 0);

  semantic_places::ClassMap class_map;
  std::string error;
  ASSERT_TRUE(class_map_text.empty() || semantic_places::ClassMap::parse(class_map_text, &class_map, &error)) << error;

  Collector c;
  ros::Subscriber place_sub = nh.subscribe("/place", 100, &Collector::place, &c);
  ros::Subscriber truth_sub = nh.subscribe("/ground_truth/place", 100, &Collector::truth, &c);
  ros::Subscriber diag_sub = nh.subscribe("/diagnostics", 100, &Collector::diagnostics, &c);

  // Wall time throughout: the simulated clock stops when the bag ends.
  const ros::WallTime start = ros::WallTime::now();
  ros::WallTime last_change = start;
  std::size_t last_count = 0;
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout)
  {
    ros::spinOnce();
    const std::size_t count = c.places_.size() + c.truths_.size();
    if (count != last_count)
    {
      last_count = count;
      last_change = ros::WallTime::now();
    }
    const bool all_truth = c.truths_.size() >= static_cast<std::size_t>(expected_scans);
    // Done when the whole ground truth arrived and /place has been quiet for a second, or nothing came for 5 s
    // after playback began.
    const double quiet = (ros::WallTime::now() - last_change).toSec();
    if ((all_truth && quiet > 1.0) || (count > 0 && quiet > 5.0))
    {
      break;
    }
    ros::WallDuration(0.01).sleep();
  }

  // Offline labels of the same scans (what `evaluate --bag` computes), when the bag and model are given.
  std::map<int64_t, int> offline;
  if (!bag_path.empty() && !model_path.empty())
  {
    semantic_places::PlaceClassifier clf;
    ASSERT_TRUE(semantic_places::PlaceClassifier::load(model_path, &clf, &error)) << error;
    std::vector<semantic_places::StampedScan> scans;
    ASSERT_TRUE(semantic_places::readScansFromBag(bag_path, "/scan", &scans, &error)) << error;
    for (const auto& s : scans)
    {
      semantic_places::PlaceEstimate est;
      offline[stampKey(s.stamp)] = clf.classify(s.scan, &est, &error) ? est.label : -1;
    }
  }

  std::size_t paired = 0;
  std::size_t raw_correct = 0;
  std::size_t filtered_correct = 0;
  std::size_t offline_mismatch = 0;
  for (const auto& kv : c.places_)
  {
    const auto truth = c.truths_.find(kv.first);
    if (truth == c.truths_.end())
    {
      continue;
    }
    const std::string expected = class_map.apply(truth->second);
    if (expected == semantic_places::UNLABELLED_CLASS)
    {
      continue;
    }
    ++paired;
    raw_correct += labelName(*kv.second, kv.second->raw_label) == expected ? 1 : 0;
    filtered_correct += labelName(*kv.second, kv.second->filtered_label) == expected ? 1 : 0;
    const auto off = offline.find(kv.first);
    if (!offline.empty() && (off == offline.end() || off->second != kv.second->raw_label))
    {
      if (++offline_mismatch <= 5)  // name the first few only
      {
        ADD_FAILURE() << "scan at " << kv.second->header.stamp << ": online raw label " << kv.second->raw_label
                      << ", offline "
                      << (off == offline.end() ? std::string("(no scan)") : std::to_string(off->second));
      }
    }
  }

  const double n = static_cast<double>(expected_scans);
  ASSERT_GE(static_cast<double>(paired), min_received_fraction * n)
      << "only " << paired << " of " << expected_scans << " scans were classified and paired with ground truth ("
      << c.places_.size() << " /place, " << c.truths_.size() << " /ground_truth/place received)";
  const double accuracy = static_cast<double>(raw_correct) / static_cast<double>(paired);
  const double filtered_accuracy = static_cast<double>(filtered_correct) / static_cast<double>(paired);
  const double bound = tolerance + (n - static_cast<double>(paired)) / n;
  std::printf(
      "online raw accuracy %.4f, filtered %.4f over %zu of %d scans (expected %.4f, bound %.5f); "
      "%zu labels differ from offline\n",
      accuracy, filtered_accuracy, paired, expected_scans, expected_accuracy, bound, offline_mismatch);
  ::testing::Test::RecordProperty("online_raw_accuracy", std::to_string(accuracy));
  ::testing::Test::RecordProperty("online_filtered_accuracy", std::to_string(filtered_accuracy));
  ::testing::Test::RecordProperty("paired_scans", static_cast<int>(paired));
  // Processing time per scan inside the nodelet (wall clock, from its diagnostics): printed, not asserted.
  double inputs = 0.0;
  double total_ms = 0.0;
  for (const auto& p : c.processing_)
  {
    inputs += p.first;
    total_ms += p.first * p.second;
  }
  if (inputs > 0.0)
  {
    std::printf("nodelet processing time per scan: mean %.3f ms, max %.3f ms over %.0f scans\n", total_ms / inputs,
                c.processing_max_ms_, inputs);
    ::testing::Test::RecordProperty("processing_mean_ms", std::to_string(total_ms / inputs));
    ::testing::Test::RecordProperty("processing_max_ms", std::to_string(c.processing_max_ms_));
  }
  EXPECT_NEAR(accuracy, expected_accuracy, bound);
  EXPECT_EQ(offline_mismatch, 0u);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_place_accuracy");
  return RUN_ALL_TESTS();
}
