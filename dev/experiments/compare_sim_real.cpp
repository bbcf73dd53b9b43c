// compare_sim_real: simulates the Intel scanner at the poses of the real Intel scans (in the frame of
// maps/ipa_vrf_intel) and compares real and simulated scans: beam-wise range differences, feature distributions
// (standardised mean shift per feature, per class) and, with --model, the classification of both.
// Research tool (dev/experiments), not part of the package.
// usage: compare_sim_real MAP.yaml SCANS.jsonl L_MAX OUT_PREFIX [MODEL.yaml|-] [CLUTTER_PER_M2]
// With a clutter density the map's room cells get clutter (training.h addClutter, sizes 0.1..0.6 m, seed 1) first.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/training.h"

using namespace semantic_places;

int main(int argc, char** argv)
{
  if (argc < 5)
  {
    std::cerr << "usage: compare_sim_real MAP.yaml SCANS.jsonl L_MAX OUT_PREFIX [MODEL.yaml]\n";
    return 2;
  }
  std::string err;
  LabelledMap map;
  ScanSequence seq;
  if (!LabelledMap::load(argv[1], &map, &err) || !readScanSequence(argv[2], &seq, &err))
  {
    std::cerr << err << "\n";
    return 1;
  }
  const double l_max = std::atof(argv[3]);
  const std::string prefix = argv[4];
  PlaceClassifier clf;
  const bool have_model = argc > 5 && std::string(argv[5]) != "-";
  if (have_model && !PlaceClassifier::load(argv[5], &clf, &err))
  {
    std::cerr << err << "\n";
    return 1;
  }
  ClassMap cm;
  ClassMap::fromArgument("office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor", &cm,
                         &err);
  ScanSimulatorConfig sc = ScanSimulatorConfig::matching(seq.entries.front().scan, l_max);
  sc.no_return = NoReturnEncoding::POSITIVE_INFINITY;
  if (argc > 6)
  {
    AugmentationOptions aug;
    aug.clutter_density = std::atof(argv[6]);
    std::vector<int> ids;
    for (const auto& kv : map.classes())
      if (cm.apply(kv.second) == "room")
        ids.push_back(kv.first);
    std::mt19937_64 rng(1);
    LabelledMap cluttered;
    if (!addClutter(map, ids, aug, &rng, &cluttered, nullptr, &err))
    {
      std::cerr << err << "\n";
      return 1;
    }
    map = cluttered;
  }
  ScanSimulator sim;
  if (!sim.setup(map, sc, &err))
  {
    std::cerr << err << "\n";
    return 1;
  }
  ScanPolicy policy;
  policy.max_range = l_max;
  const LaserFeatureExtractor ex;
  const std::size_t nf = ex.size();
  std::ofstream beams(prefix + "_scans.tsv");
  beams << "idx\tlabel\treal_maxfrac\tsim_maxfrac\treal_mean\tsim_mean\tmedian_absdiff\tfrac_real_shorter_0.3\t"
           "frac_real_longer_0.3\tpred_real\tpred_sim\tdist_other_class\n";
  // per class: sums for real and sim features
  std::map<std::string, std::vector<double>> sr, sr2, ss, ss2, sd;
  std::map<std::string, std::size_t> n;
  std::map<std::string, std::map<std::string, std::size_t>> conf_real, conf_sim;
  std::vector<float> fr(nf), fs(nf);
  for (std::size_t k = 0; k < seq.entries.size(); ++k)
  {
    const auto& e = seq.entries[k];
    const std::string label = cm.apply(e.label);
    if (label == UNLABELLED_CLASS || !e.pose)
    {
      continue;
    }
    LaserScan s;
    sim.simulate((*e.pose)[0], (*e.pose)[1], (*e.pose)[2], nullptr, &s);
    CleanScan cr, cs;
    if (!cleanScan(e.scan, policy, &cr, &err) || !cleanScan(s, policy, &cs, &err))
    {
      continue;
    }
    if (!ex.extract(cr, fr.data(), &err) || !ex.extract(cs, fs.data(), &err))
    {
      continue;
    }
    std::vector<double> ad;
    std::size_t shorter = 0, longer = 0, mr = 0, ms = 0;
    double mean_r = 0, mean_s = 0;
    for (std::size_t i = 0; i < cr.size(); ++i)
    {
      ad.push_back(std::fabs(cr.ranges[i] - cs.ranges[i]));
      shorter += cr.ranges[i] < cs.ranges[i] - 0.3;
      longer += cr.ranges[i] > cs.ranges[i] + 0.3;
      mr += cr.max_range[i];
      ms += cs.max_range[i];
      mean_r += cr.ranges[i];
      mean_s += cs.ranges[i];
    }
    std::nth_element(ad.begin(), ad.begin() + ad.size() / 2, ad.end());
    const double m = static_cast<double>(cr.size());
    std::string pr = "-", ps = "-";
    if (have_model)
    {
      PlaceEstimate a, b;
      clf.classify(e.scan, &a, &err);
      clf.classify(s, &b, &err);
      pr = clf.classes()[a.label];
      ps = clf.classes()[b.label];
      ++conf_real[label][pr];
      ++conf_sim[label][ps];
    }
    // Distance (m, searched up to 3 m) from the pose to the nearest labelled cell of another (renamed) class.
    double d_other = 3.0;
    {
      int c0 = 0, r0 = 0;
      map.worldToCell((*e.pose)[0], (*e.pose)[1], &c0, &r0);
      const int rad = static_cast<int>(3.0 / map.resolution());
      for (int dr = -rad; dr <= rad; ++dr)
        for (int dc = -rad; dc <= rad; ++dc)
        {
          const int id = map.classId(c0 + dc, r0 + dr);
          if (id == 0)
            continue;
          const std::string other = cm.apply(map.classNameOf(id));
          if (other != label)
            d_other = std::min(d_other, std::hypot(dc, dr) * map.resolution());
        }
    }
    beams << k << "\t" << label << "\t" << mr / m << "\t" << ms / m << "\t" << mean_r / m << "\t" << mean_s / m << "\t"
          << ad[ad.size() / 2] << "\t" << shorter / m << "\t" << longer / m << "\t" << pr << "\t" << ps << "\t"
          << d_other << "\n";
    for (const std::string& c : {label, std::string("all")})
    {
      auto init = [&](std::map<std::string, std::vector<double>>& v)
      {
        if (v[c].empty())
          v[c].assign(nf, 0.0);
      };
      init(sr), init(sr2), init(ss), init(ss2), init(sd);
      ++n[c];
      for (std::size_t f = 0; f < nf; ++f)
      {
        sr[c][f] += fr[f];
        sr2[c][f] += double(fr[f]) * fr[f];
        ss[c][f] += fs[f];
        ss2[c][f] += double(fs[f]) * fs[f];
        sd[c][f] += std::fabs(double(fr[f]) - fs[f]);
      }
    }
  }
  std::ofstream feat(prefix + "_features.tsv");
  feat << "class\tfeature\tn\treal_mean\treal_std\tsim_mean\tsim_std\tshift_in_pooled_std\tmean_abs_pair_diff_in_std\n";
  for (const auto& kv : n)
  {
    const std::string& c = kv.first;
    const double N = double(kv.second);
    for (std::size_t f = 0; f < nf; ++f)
    {
      const double mr = sr[c][f] / N, ms = ss[c][f] / N;
      const double vr = std::max(0.0, sr2[c][f] / N - mr * mr), vs = std::max(0.0, ss2[c][f] / N - ms * ms);
      const double pooled = std::sqrt(0.5 * (vr + vs)) + 1e-12;
      feat << c << "\t" << ex.names()[f] << "\t" << kv.second << "\t" << mr << "\t" << std::sqrt(vr) << "\t" << ms
           << "\t" << std::sqrt(vs) << "\t" << (mr - ms) / pooled << "\t" << sd[c][f] / N / pooled << "\n";
    }
  }
  if (have_model)
  {
    for (auto* cf : {&conf_real, &conf_sim})
    {
      std::size_t ok = 0, tot = 0;
      std::cout << (cf == &conf_real ? "real scans" : "simulated at the real poses") << ":";
      for (const auto& kv : *cf)
      {
        std::size_t row = 0;
        for (const auto& p : kv.second)
          row += p.second;
        const std::size_t hit = kv.second.count(kv.first) ? kv.second.at(kv.first) : 0;
        std::cout << " " << kv.first << " recall " << double(hit) / row << " (" << row << ")";
        ok += hit;
        tot += row;
      }
      std::cout << "; accuracy " << double(ok) / tot << "\n";
    }
  }
  return 0;
}
