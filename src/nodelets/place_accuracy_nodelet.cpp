// semantic_places/PlaceAccuracy: scores the classifier's `place` against a ground-truth `ground_truth` topic (both
// semantic_places/PlaceClassification, paired by header stamp, e.g. a bag of simulate_run replayed through the
// pipeline) and reports raw and HMM-filtered accuracy: a log line every ~report_period, diagnostics, and the final
// tables on stdout (and, with ~report_file, as JSON written atomically) once the input has been idle for
// ~final_after_idle seconds (the bag ended) and again at unload. With ~exit_after_final (the node only: it ends
// the process) the node exits after the final report, so a launch file can end when the bag is scored.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/core/atomic_file.h>
#include <semantic_places/core/class_map.h>
#include <semantic_places/core/evaluation.h>
#include <semantic_places/core/time_jump_detector.h>
#include <semantic_places/ros/time_jumps.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace semantic_places
{
class PlaceAccuracyNodelet : public nodelet::Nodelet
{
public:
  ~PlaceAccuracyNodelet() override;

private:
  void onInit() override;
  void placeCb(const semantic_places::PlaceClassification::ConstPtr& msg);
  void truthCb(const semantic_places::PlaceClassification::ConstPtr& msg);
  /// Scores every place message whose stamp has a ground truth; keeps the unmatched ones for a while.
  void match();
  void logProgress(const ros::WallTimerEvent& event);
  void checkIdle(const ros::WallTimerEvent& event);
  /// The final tables to stdout and ~report_file; caller holds mutex_.
  void writeFinal();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  std::string summary() const;

  /// Stamps as integer nanoseconds: the two topics carry the same scan stamp.
  static int64_t key(const ros::Time& t)
  {
    return static_cast<int64_t>(t.toNSec());
  }

  ClassMap class_map_;
  std::string report_file_;
  double report_period_ = 10.0;
  double final_after_idle_ = 3.0;
  bool exit_after_final_ = false;
  ros::Subscriber place_sub_, truth_sub_;
  ros::WallTimer progress_timer_, idle_timer_;
  ros::WallTime last_message_;
  std::size_t reported_total_ = 0;  ///< raw_.total() at the last final report
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;

  mutable std::mutex mutex_;
  std::map<int64_t, semantic_places::PlaceClassification::ConstPtr> pending_places_;
  std::map<int64_t, std::string> pending_truths_;  ///< ground-truth class name (after the class map)
  std::vector<std::string> classes_;               ///< the classifier's, from the first place message
  ConfusionMatrix raw_, filtered_;
  std::size_t unmatched_dropped_ = 0;
  TimeJumpDetector time_jumps_;  ///< on the place stamps; a jump back (bag loop) starts a new run's statistics
  std::size_t runs_ = 1;         ///< runs scored so far, this one included
  bool jumped_ = false;          ///< a jump since the last diagnostics report (which must then be forced)
};

namespace
{
/// The class name of label i of a PlaceClassification, or "" for none.
std::string labelName(const semantic_places::PlaceClassification& msg, int i)
{
  return i >= 0 && static_cast<std::size_t>(i) < msg.class_names.size() ? msg.class_names[static_cast<std::size_t>(i)]
                                                                        : std::string();
}

/// How many unmatched messages per topic are kept (a few seconds at 40 Hz); older ones count as dropped.
constexpr std::size_t MAX_PENDING = 400;
}  // namespace

void PlaceAccuracyNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string class_map;
  pnh.param<std::string>("class_map", class_map, "");
  pnh.param<std::string>("report_file", report_file_, "");
  pnh.param("report_period", report_period_, report_period_);
  pnh.param("final_after_idle", final_after_idle_, final_after_idle_);
  pnh.param("exit_after_final", exit_after_final_, exit_after_final_);
  std::string error;
  if (!class_map.empty() && !ClassMap::fromArgument(class_map, &class_map_, &error))
  {
    NODELET_FATAL("parameter ~class_map: %s; not subscribing", error.c_str());
    return;
  }
  if (!std::isfinite(report_period_) || report_period_ < 0.0)
  {
    NODELET_FATAL("parameter ~report_period must be a finite number of seconds >= 0 (0: no progress lines), not %g",
                  report_period_);
    return;
  }
  if (!std::isfinite(final_after_idle_) || final_after_idle_ <= 0.0)
  {
    NODELET_FATAL("parameter ~final_after_idle must be a finite number of seconds > 0, not %g", final_after_idle_);
    return;
  }
  TimeJumpConfig time_config;
  if (!readTimeJumpConfig(pnh, &time_config, &error))
  {
    NODELET_FATAL("%s; not subscribing", error.c_str());
    return;
  }
  time_jumps_ = TimeJumpDetector(time_config);
  last_message_ = ros::WallTime::now();
  place_sub_ = nh.subscribe("place", 200, &PlaceAccuracyNodelet::placeCb, this);
  truth_sub_ = nh.subscribe("ground_truth", 200, &PlaceAccuracyNodelet::truthCb, this);
  if (report_period_ > 0.0)
  {
    progress_timer_ = nh.createWallTimer(ros::WallDuration(report_period_), &PlaceAccuracyNodelet::logProgress, this);
  }
  idle_timer_ = nh.createWallTimer(ros::WallDuration(0.25), &PlaceAccuracyNodelet::checkIdle, this);
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID("none");
  diagnostics_->add("place accuracy", this, &PlaceAccuracyNodelet::diagnose);
  NODELET_INFO("scoring %s against %s (paired by stamp)%s%s", place_sub_.getTopic().c_str(),
               truth_sub_.getTopic().c_str(), report_file_.empty() ? "" : "; final report to ", report_file_.c_str());
}

PlaceAccuracyNodelet::~PlaceAccuracyNodelet()
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (raw_.total() > reported_total_)
  {
    writeFinal();  // at shutdown rosout may be gone already: stdout and the file only
  }
}

void PlaceAccuracyNodelet::writeFinal()
{
  reported_total_ = raw_.total();
  std::cout << summary() << std::flush;
  if (!report_file_.empty())
  {
    std::string error;
    const std::string json = "{\"raw\": " + toJson(raw_, 2) + ",\n\"filtered\": " + toJson(filtered_, 2) + "}\n";
    if (!writeFileAtomic(report_file_, json, &error))
    {
      std::cerr << "place_accuracy: cannot write ~report_file: " << error << "\n";
    }
  }
}

void PlaceAccuracyNodelet::checkIdle(const ros::WallTimerEvent& /*event*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (raw_.total() == reported_total_ || (ros::WallTime::now() - last_message_).toSec() < final_after_idle_)
  {
    return;
  }
  writeFinal();
  if (exit_after_final_)
  {
    ros::requestShutdown();
  }
}

void PlaceAccuracyNodelet::placeCb(const semantic_places::PlaceClassification::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  last_message_ = ros::WallTime::now();
  const double now = clockSeconds();
  const StampVerdict verdict = time_jumps_.check(msg->header.stamp.toSec(), now);
  if (verdict == StampVerdict::FUTURE)
  {
    NODELET_WARN_THROTTLE(10.0, "place stamped %.3f s, more than ~max_future (%g s) ahead of ROS time: not scored",
                          msg->header.stamp.toSec(), time_jumps_.config().max_future);
    return;
  }
  if (verdict == StampVerdict::JUMP_BACK)
  {
    // A new run (bag loop): report the finished one, then score the new one from zero. Ground truths of the new
    // run that came before this message are kept; those of the old run (newer stamps) go.
    if (raw_.total() > reported_total_)
    {
      writeFinal();
    }
    NODELET_WARN(
        "%s: time jumped back on 'place': stamp %.3f s after %.3f s (ROS time %.3f s): run %zu ended (%zu "
        "scans scored), starting the statistics of run %zu",
        getName().c_str(), msg->header.stamp.toSec(), time_jumps_.jumpedFrom(), now, runs_, raw_.total(), runs_ + 1);
    ++runs_;
    jumped_ = true;
    raw_ = ConfusionMatrix(classes_);
    filtered_ = ConfusionMatrix(classes_);
    reported_total_ = 0;
    pending_places_.clear();
    const int64_t newest_kept = key(msg->header.stamp + ros::Duration(time_jumps_.config().jump_tolerance));
    pending_truths_.erase(pending_truths_.upper_bound(newest_kept), pending_truths_.end());
  }
  if (classes_.empty())
  {
    classes_ = msg->class_names;
    raw_ = ConfusionMatrix(classes_);
    filtered_ = ConfusionMatrix(classes_);
  }
  else if (msg->class_names != classes_)
  {
    NODELET_WARN_THROTTLE(10.0, "place message with other class names than the first one: not scored");
    return;
  }
  pending_places_[key(msg->header.stamp)] = msg;
  match();
}

void PlaceAccuracyNodelet::truthCb(const semantic_places::PlaceClassification::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  last_message_ = ros::WallTime::now();
  if (time_jumps_.isFuture(msg->header.stamp.toSec(), clockSeconds()))
  {
    NODELET_WARN_THROTTLE(10.0, "ground truth stamped %.3f s, more than ~max_future ahead of ROS time: ignored",
                          msg->header.stamp.toSec());
    return;
  }
  pending_truths_[key(msg->header.stamp)] = class_map_.apply(labelName(*msg, msg->raw_label));
  match();
}

void PlaceAccuracyNodelet::match()
{
  for (auto it = pending_places_.begin(); it != pending_places_.end();)
  {
    const auto truth = pending_truths_.find(it->first);
    if (truth == pending_truths_.end())
    {
      ++it;
      continue;
    }
    const semantic_places::PlaceClassification& place = *it->second;
    const std::string& name = truth->second;
    if (name.empty() || name == UNLABELLED_CLASS)
    {
      raw_.addSkippedUnlabelled();
      filtered_.addSkippedUnlabelled();
    }
    else if (raw_.indexOf(name) < 0)
    {
      raw_.addSkippedUnknownClass();
      filtered_.addSkippedUnknownClass();
    }
    else if (place.raw_label >= 0)
    {
      raw_.add(raw_.indexOf(name), place.raw_label);
      filtered_.add(filtered_.indexOf(name), place.filtered_label);
    }
    pending_truths_.erase(truth);
    it = pending_places_.erase(it);
  }
  // Bounded memory: the oldest unmatched messages go (a topic without its partner, or lost messages).
  while (pending_places_.size() > MAX_PENDING)
  {
    pending_places_.erase(pending_places_.begin());
    ++unmatched_dropped_;
  }
  while (pending_truths_.size() > MAX_PENDING)
  {
    pending_truths_.erase(pending_truths_.begin());
    ++unmatched_dropped_;
  }
}

std::string PlaceAccuracyNodelet::summary() const
{
  std::ostringstream out;
  out << "place accuracy against the ground truth: " << raw_.total() << " scans scored\n";
  out << "raw (single scans):\n";
  printTable(raw_, out);
  out << "HMM-filtered:\n";
  printTable(filtered_, out);
  out << std::fixed << std::setprecision(2) << "raw " << 100.0 * raw_.accuracy() << " % -> filtered "
      << 100.0 * filtered_.accuracy() << " % (" << unmatched_dropped_ << " messages without a partner dropped)\n";
  return out.str();
}

void PlaceAccuracyNodelet::logProgress(const ros::WallTimerEvent& /*event*/)
{
  bool jumped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jumped = jumped_;
    jumped_ = false;
    if (raw_.total() > 0)
    {
      NODELET_INFO("%zu scans scored: raw %.2f %%, filtered %.2f %%", raw_.total(), 100.0 * raw_.accuracy(),
                   100.0 * filtered_.accuracy());
    }
  }
  if (jumped)
  {
    diagnostics_->force_update();  // update() would wait until ROS time passes the old run's next report time
  }
  else
  {
    diagnostics_->update();  // calls diagnose(), which takes the lock itself
  }
}

void PlaceAccuracyNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (raw_.total() == 0)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no place message paired with a ground truth yet");
  }
  else
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "raw %.2f %%, filtered %.2f %%", 100.0 * raw_.accuracy(),
                  100.0 * filtered_.accuracy());
  }
  stat.add("scans scored", raw_.total());
  stat.add("raw accuracy", raw_.accuracy());
  stat.add("filtered accuracy", filtered_.accuracy());
  stat.add("unmatched dropped", unmatched_dropped_);
  stat.add("run", runs_);
  stat.add("time jumps back (total)", time_jumps_.jumps());
  stat.add("future stamps skipped (total)", time_jumps_.future());
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::PlaceAccuracyNodelet, nodelet::Nodelet)
