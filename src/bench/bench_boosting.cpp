/**
 * @file bench_boosting.cpp
 * @brief Benchmark of our presorted AdaBoost trainer (Rottmann et al. 2005, Table 1) against OpenCV's
 *        cv::ml::Boost on identical data, in one process (boosting.md sections 4 and 6).
 *
 * Usage: bench_boosting [--n 38500] [--test-n 10000] [--features 150] [--rounds 500] [--threads 2]
 *                       [--histogram-bins 256] [--opencv-rounds R] [--skip-opencv] [--csv FILE --positive CLASS]
 *                       [--seed S] [--json FILE]
 *
 * Ours is run twice on the same presorted data: the exact presorted stump search (the default of the library) and
 * the histogram variant with --histogram-bins quantile bins (BoostingConfig::histogram_bins; 0 skips that run).
 *
 * Synthetic data (default): N training and test-n test rows of F features; the first 10 are informative
 * (linear), feature 10 enters quadratically, the last 8 are small counts (ties) of which 2 are informative; the
 * labels have 5% noise. --csv loads a dataset instead: a header line with a "label" column (class names) and
 * numeric feature columns; --positive names the positive class (default: the first label seen); 25% of the rows
 * (every 4th) are the test set.
 *
 * OpenCV: Boost REAL, setWeakCount(R), setMaxDepth(1), setWeightTrimRate(0), setUseSurrogates(false); margins with
 * DTrees::PREDICT_SUM (StatModel::RAW_OUTPUT returns the label for Boost, boosting.md section 6, trap 1).
 * --opencv-rounds R < rounds times R rounds and extrapolates linearly to `rounds` (reported as extrapolated).
 */
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/adaboost.h"
#include "semantic_places/core/dataset.h"

namespace
{
using semantic_places::BinaryBooster;
using semantic_places::BinaryProblem;
using semantic_places::BoostingConfig;
using semantic_places::Dataset;
using semantic_places::SortedFeatures;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Options
{
  std::size_t n = 38500;
  std::size_t test_n = 10000;
  std::size_t features = 150;
  int rounds = 500;
  int opencv_rounds = -1;  // -1: = rounds
  int threads = 2;
  int histogram_bins = 256;  // 0: no histogram run
  bool skip_opencv = false;
  std::string csv;
  std::string positive;
  std::string json;
  std::uint64_t seed = 1;
};

void usage()
{
  std::printf(
      "usage: bench_boosting [--n N] [--test-n N] [--features F] [--rounds R] [--threads T]\n"
      "                      [--histogram-bins B (0 = none, else 2..256; default 256)] [--opencv-rounds R]\n"
      "                      [--skip-opencv] [--csv FILE [--positive CLASS]] [--seed S] [--json FILE]\n");
}

bool parseArgs(int argc, char** argv, Options* o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char*
    {
      if (i + 1 >= argc)
      {
        std::fprintf(stderr, "%s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--n")
    {
      o->n = std::strtoull(value("--n"), nullptr, 10);
    }
    else if (a == "--test-n")
    {
      o->test_n = std::strtoull(value("--test-n"), nullptr, 10);
    }
    else if (a == "--features")
    {
      o->features = std::strtoull(value("--features"), nullptr, 10);
    }
    else if (a == "--rounds")
    {
      o->rounds = std::atoi(value("--rounds"));
    }
    else if (a == "--opencv-rounds")
    {
      o->opencv_rounds = std::atoi(value("--opencv-rounds"));
    }
    else if (a == "--threads")
    {
      o->threads = std::atoi(value("--threads"));
    }
    else if (a == "--histogram-bins")
    {
      o->histogram_bins = std::atoi(value("--histogram-bins"));
    }
    else if (a == "--skip-opencv")
    {
      o->skip_opencv = true;
    }
    else if (a == "--csv")
    {
      o->csv = value("--csv");
    }
    else if (a == "--positive")
    {
      o->positive = value("--positive");
    }
    else if (a == "--json")
    {
      o->json = value("--json");
    }
    else if (a == "--seed")
    {
      o->seed = std::strtoull(value("--seed"), nullptr, 10);
    }
    else if (a == "--help" || a == "-h")
    {
      usage();
      std::exit(0);
    }
    else
    {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      usage();
      return false;
    }
  }
  if (o->rounds < 1 || o->features < 12 || o->n < 100 || o->test_n < 1)
  {
    std::fprintf(stderr, "need --rounds >= 1, --features >= 12, --n >= 100, --test-n >= 1\n");
    return false;
  }
  if (o->histogram_bins != 0 && (o->histogram_bins < 2 || o->histogram_bins > 256))
  {
    std::fprintf(stderr, "need --histogram-bins 0 or 2..256\n");
    return false;
  }
  if (o->opencv_rounds < 0 || o->opencv_rounds > o->rounds)
  {
    o->opencv_rounds = o->rounds;
  }
  return true;
}

/// Synthetic binary data (class 1 = positive).
Dataset synthetic(std::size_t n, std::size_t num_features, std::uint64_t seed)
{
  Dataset d;
  for (std::size_t f = 0; f < num_features; ++f)
  {
    d.feature_names.push_back("f" + std::to_string(f));
  }
  d.class_names = {"negative", "positive"};
  d.values.reserve(n * num_features);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> x(num_features);
  const std::size_t first_count = num_features - 8;
  for (std::size_t i = 0; i < n; ++i)
  {
    double s = 0.0;
    for (std::size_t f = 0; f < first_count; ++f)
    {
      x[f] = g(rng);
    }
    for (std::size_t f = first_count; f < num_features; ++f)
    {
      x[f] = static_cast<float>(static_cast<int>(u(rng) * 6.0));  // counts 0..5
    }
    for (std::size_t f = 0; f < 10; ++f)
    {
      s += x[f] / (1.0 + 0.3 * static_cast<double>(f));
    }
    s += 0.5 * (x[10] * x[10] - 1.0);
    s += 0.3 * (x[first_count] - 2.5) - 0.4 * std::fabs(x[first_count + 1] - 2.5);
    int label = s > 0.0 ? 1 : 0;
    if (u(rng) < 0.05)
    {
      label = 1 - label;
    }
    d.add(x.data(), label);
  }
  return d;
}

/// Reads a CSV with a "label" column; the positive class becomes 1, all others 0.
bool loadCsv(const std::string& path, const std::string& positive_name, Dataset* train, Dataset* test,
             std::string* positive_used)
{
  std::ifstream in(path);
  if (!in)
  {
    std::fprintf(stderr, "%s: cannot open\n", path.c_str());
    return false;
  }
  std::string line;
  if (!std::getline(in, line))
  {
    std::fprintf(stderr, "%s: empty\n", path.c_str());
    return false;
  }
  std::vector<std::string> header;
  {
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ','))
    {
      header.push_back(cell);
    }
  }
  const auto label_it = std::find(header.begin(), header.end(), "label");
  if (label_it == header.end())
  {
    std::fprintf(stderr, "%s: no 'label' column\n", path.c_str());
    return false;
  }
  const std::size_t label_col = static_cast<std::size_t>(label_it - header.begin());
  Dataset d;
  for (std::size_t c = 0; c < header.size(); ++c)
  {
    if (c != label_col)
    {
      d.feature_names.push_back(header[c]);
    }
  }
  d.class_names = {"negative", "positive"};
  // Dataset::add() appends numFeatures() values, so the names must be in place before the first row.
  train->feature_names = test->feature_names = d.feature_names;
  train->class_names = test->class_names = d.class_names;
  std::string positive = positive_name;
  std::vector<float> x(d.feature_names.size());
  std::size_t row = 0;
  while (std::getline(in, line))
  {
    if (line.empty())
    {
      continue;
    }
    std::stringstream s(line);
    std::string cell;
    std::size_t c = 0;
    std::size_t f = 0;
    std::string label;
    while (std::getline(s, cell, ','))
    {
      if (c == label_col)
      {
        label = cell;
      }
      else if (f < x.size())
      {
        x[f++] = std::strtof(cell.c_str(), nullptr);
      }
      ++c;
    }
    if (c != header.size())
    {
      std::fprintf(stderr, "%s: row %zu has %zu cells, header %zu\n", path.c_str(), row + 2, c, header.size());
      return false;
    }
    if (positive.empty())
    {
      positive = label;
    }
    (row % 4 == 3 ? test : train)->add(x.data(), label == positive ? 1 : 0);
    ++row;
  }
  *positive_used = positive;
  return train->size() > 0 && test->size() > 0;
}

double accuracyOf(const BinaryBooster& b, const Dataset& test)
{
  std::size_t correct = 0;
  for (std::size_t i = 0; i < test.size(); ++i)
  {
    correct += (b.classify(test.row(i)) > 0) == (test.labels[i] == 1) ? 1 : 0;
  }
  return static_cast<double>(correct) / static_cast<double>(test.size());
}

cv::Mat samplesOf(const Dataset& d)
{
  cv::Mat m(static_cast<int>(d.size()), static_cast<int>(d.numFeatures()), CV_32F);
  std::copy(d.values.begin(), d.values.end(), m.ptr<float>(0));
  return m;
}

}  // namespace

int main(int argc, char** argv)
{
  Options opt;
  if (!parseArgs(argc, argv, &opt))
  {
    return 2;
  }
  Dataset train;
  Dataset test;
  std::string source = "synthetic";
  if (!opt.csv.empty())
  {
    std::string positive;
    train = Dataset();
    test = Dataset();
    if (!loadCsv(opt.csv, opt.positive, &train, &test, &positive))
    {
      return 1;
    }
    source = opt.csv + " (positive: " + positive + ")";
  }
  else
  {
    train = synthetic(opt.n, opt.features, opt.seed);
    test = synthetic(opt.test_n, opt.features, opt.seed + 1000);
  }
  const std::size_t n = train.size();
  const std::size_t num_features = train.numFeatures();
  std::printf("data: %s, %zu training rows, %zu test rows, %zu features, %d rounds, %d threads\n", source.c_str(), n,
              test.size(), num_features, opt.rounds, opt.threads);

  // ---- ours
  const auto t_sort = Clock::now();
  SortedFeatures sorted(train, opt.threads);
  const double sort_s = since(t_sort);
  BinaryProblem problem = semantic_places::makeBinaryProblem(train, {1}, {0}, nullptr);
  problem.name = "bench";
  BoostingConfig config;
  config.threads = opt.threads;
  config.select_rounds_by_validation = false;
  config.calibrate = false;
  config.progress_every = 0;

  config.max_rounds = 1;
  const BinaryBooster one = BinaryBooster::train(sorted, problem, config);
  const double one_round_s = one.record().boost_seconds;

  config.max_rounds = opt.rounds;
  const auto t_train = Clock::now();
  BinaryBooster ours = BinaryBooster::train(sorted, problem, config);
  const double train_s = since(t_train);
  const double ours_total_s = sort_s + train_s;
  const int ours_rounds = ours.record().rounds_trained;
  const double ours_acc = accuracyOf(ours, test);

  const auto t_classify = Clock::now();
  double checksum = 0.0;
  for (std::size_t i = 0; i < test.size(); ++i)
  {
    checksum += ours.margin(test.row(i));
  }
  const double classify_us = 1e6 * since(t_classify) / static_cast<double>(test.size());

  std::printf(
      "ours: presort %.3f s, one round %.2f ms, %d rounds: %.3f s (subset %.3f s + boosting %.3f s = "
      "%.2f ms/round), total %.3f s\n",
      sort_s, 1e3 * one_round_s, ours_rounds, train_s, ours.record().prepare_seconds, ours.record().boost_seconds,
      1e3 * ours.record().boost_seconds / std::max(ours_rounds, 1), ours_total_s);
  std::printf("ours: test accuracy %.4f (training error %.4f), margin of %zu stumps %.2f us/sample (checksum %.3g)\n",
              ours_acc, ours.record().training_error.empty() ? 0.0 : ours.record().training_error.back(), ours.rounds(),
              classify_us, checksum);

  // ---- ours, histogram variant (same presorted data; binning is part of its training time)
  const bool run_histogram = opt.histogram_bins > 0;
  double hist_train_s = 0.0;
  double hist_total_s = 0.0;
  double hist_acc = 0.0;
  double hist_acc_at_cv_rounds = 0.0;
  int hist_rounds = 0;
  BinaryBooster hist;
  if (run_histogram)
  {
    config.histogram_bins = opt.histogram_bins;
    const auto t_hist = Clock::now();
    hist = BinaryBooster::train(sorted, problem, config);
    hist_train_s = since(t_hist);
    hist_total_s = sort_s + hist_train_s;
    hist_rounds = hist.record().rounds_trained;
    hist_acc = accuracyOf(hist, test);
    hist_acc_at_cv_rounds = hist_acc;
    config.histogram_bins = 0;
    std::printf(
        "ours (histogram, %d bins): %d rounds: %.3f s (binning %.3f s + boosting %.3f s = %.2f ms/round), total "
        "%.3f s incl. presort; %.2fx faster than exact\n",
        opt.histogram_bins, hist_rounds, hist_train_s, hist.record().prepare_seconds, hist.record().boost_seconds,
        1e3 * hist.record().boost_seconds / std::max(hist_rounds, 1), hist_total_s, ours_total_s / hist_total_s);
    std::printf("ours (histogram): test accuracy %.4f (training error %.4f); exact %.4f\n", hist_acc,
                hist.record().training_error.empty() ? 0.0 : hist.record().training_error.back(), ours_acc);
  }

  // ---- OpenCV
  double cv_s = 0.0;
  double cv_full_s = 0.0;
  double cv_acc = 0.0;
  double cv_sum_agree = 0.0;
  double ours_acc_at_cv_rounds = ours_acc;
  bool extrapolated = false;
  if (!opt.skip_opencv)
  {
    const cv::Mat samples = samplesOf(train);
    cv::Mat responses(static_cast<int>(n), 1, CV_32S);
    for (std::size_t i = 0; i < n; ++i)
    {
      responses.at<int>(static_cast<int>(i)) = train.labels[i];
    }
    cv::Ptr<cv::ml::Boost> boost = cv::ml::Boost::create();  // static: assign the returned Ptr (trap 4)
    boost->setBoostType(cv::ml::Boost::REAL);
    boost->setWeakCount(opt.opencv_rounds);
    boost->setMaxDepth(1);
    boost->setWeightTrimRate(0.0);
    boost->setUseSurrogates(false);
    boost->setCVFolds(0);
    const cv::Ptr<cv::ml::TrainData> data = cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses);
    std::printf("opencv: training cv::ml::Boost REAL, %d weak learners of depth 1, trim 0 ...\n", opt.opencv_rounds);
    std::fflush(stdout);
    const auto t_cv = Clock::now();
    boost->train(data);
    cv_s = since(t_cv);
    extrapolated = opt.opencv_rounds < opt.rounds;
    cv_full_s = cv_s * static_cast<double>(opt.rounds) / static_cast<double>(opt.opencv_rounds);

    const cv::Mat test_samples = samplesOf(test);
    cv::Mat labels;
    cv::Mat sums;
    boost->predict(test_samples, labels);
    boost->predict(test_samples, sums, cv::ml::DTrees::PREDICT_SUM);
    std::size_t correct = 0;
    std::size_t agree = 0;
    for (std::size_t i = 0; i < test.size(); ++i)
    {
      const int label = static_cast<int>(std::lround(labels.at<float>(static_cast<int>(i))));
      correct += label == test.labels[i] ? 1 : 0;
      agree += (sums.at<float>(static_cast<int>(i)) > 0.0f) == (label == 1) ? 1 : 0;
    }
    cv_acc = static_cast<double>(correct) / static_cast<double>(test.size());
    cv_sum_agree = static_cast<double>(agree) / static_cast<double>(test.size());
    if (extrapolated)
    {
      BinaryBooster truncated = ours;
      truncated.truncate(static_cast<std::size_t>(opt.opencv_rounds));
      ours_acc_at_cv_rounds = accuracyOf(truncated, test);
      if (run_histogram)
      {
        BinaryBooster hist_truncated = hist;
        hist_truncated.truncate(static_cast<std::size_t>(opt.opencv_rounds));
        hist_acc_at_cv_rounds = accuracyOf(hist_truncated, test);
      }
    }
    std::printf(
        "opencv: %d rounds %.2f s (%.3f s/round), test accuracy %.4f (sign of PREDICT_SUM agrees with the "
        "label on %.4f)\n",
        opt.opencv_rounds, cv_s, cv_s / opt.opencv_rounds, cv_acc, cv_sum_agree);
    if (extrapolated)
    {
      std::printf(
          "opencv: EXTRAPOLATED linearly to %d rounds: %.1f s; ours truncated to %d rounds: test accuracy "
          "%.4f\n",
          opt.rounds, cv_full_s, opt.opencv_rounds, ours_acc_at_cv_rounds);
    }
    std::printf(
        "speed-up (opencv %d rounds%s / ours %d rounds incl. presort): %.1fx; test accuracy ours %.4f vs "
        "opencv %.4f\n",
        opt.rounds, extrapolated ? ", extrapolated" : "", ours_rounds, cv_full_s / ours_total_s,
        extrapolated ? ours_acc_at_cv_rounds : ours_acc, cv_acc);
    if (run_histogram)
    {
      std::printf(
          "speed-up (opencv %d rounds%s / ours histogram %d rounds incl. presort): %.1fx; test accuracy histogram "
          "%.4f vs opencv %.4f\n",
          opt.rounds, extrapolated ? ", extrapolated" : "", hist_rounds, cv_full_s / hist_total_s,
          hist_acc_at_cv_rounds, cv_acc);
    }
  }

  if (!opt.json.empty())
  {
    std::FILE* f = std::fopen(opt.json.c_str(), "w");
    if (f == nullptr)
    {
      std::fprintf(stderr, "%s: cannot write\n", opt.json.c_str());
      return 1;
    }
    std::fprintf(f,
                 "{\n  \"data\": \"%s\",\n  \"train_rows\": %zu,\n  \"test_rows\": %zu,\n  \"features\": %zu,\n"
                 "  \"rounds\": %d,\n  \"threads\": %d,\n  \"ours\": {\"presort_s\": %.6f, \"one_round_s\": %.6f, "
                 "\"train_s\": %.6f, \"boost_s\": %.6f, \"ms_per_round\": %.4f, \"total_s\": %.6f, "
                 "\"rounds_trained\": %d, \"test_accuracy\": %.6f, \"margin_us_per_sample\": %.4f},\n",
                 opt.csv.empty() ? "synthetic" : opt.csv.c_str(), n, test.size(), num_features, opt.rounds, opt.threads,
                 sort_s, one_round_s, train_s, ours.record().boost_seconds,
                 1e3 * ours.record().boost_seconds / std::max(ours_rounds, 1), ours_total_s, ours_rounds, ours_acc,
                 classify_us);
    if (run_histogram)
    {
      std::fprintf(f,
                   "  \"histogram\": {\"bins\": %d, \"train_s\": %.6f, \"binning_s\": %.6f, \"boost_s\": %.6f, "
                   "\"ms_per_round\": %.4f, \"total_s\": %.6f, \"rounds_trained\": %d, \"test_accuracy\": %.6f},\n",
                   opt.histogram_bins, hist_train_s, hist.record().prepare_seconds, hist.record().boost_seconds,
                   1e3 * hist.record().boost_seconds / std::max(hist_rounds, 1), hist_total_s, hist_rounds, hist_acc);
    }
    else
    {
      std::fprintf(f, "  \"histogram\": null,\n");
    }
    if (opt.skip_opencv)
    {
      std::fprintf(f, "  \"opencv\": null\n}\n");
    }
    else
    {
      std::fprintf(f,
                   "  \"opencv\": {\"rounds_timed\": %d, \"train_s\": %.6f, \"s_per_round\": %.6f, "
                   "\"train_s_at_rounds\": %.6f, \"extrapolated\": %s, \"test_accuracy\": %.6f, "
                   "\"predict_sum_agreement\": %.6f},\n  \"ours_test_accuracy_at_opencv_rounds\": %.6f,\n"
                   "  \"histogram_test_accuracy_at_opencv_rounds\": %.6f,\n"
                   "  \"speedup\": %.3f,\n  \"histogram_speedup\": %.3f\n}\n",
                   opt.opencv_rounds, cv_s, cv_s / opt.opencv_rounds, cv_full_s, extrapolated ? "true" : "false",
                   cv_acc, cv_sum_agree, ours_acc_at_cv_rounds, run_histogram ? hist_acc_at_cv_rounds : 0.0,
                   cv_full_s / ours_total_s, run_histogram ? cv_full_s / hist_total_s : 0.0);
    }
    std::fclose(f);
  }
  return 0;
}
