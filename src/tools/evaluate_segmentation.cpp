// evaluate_segmentation: recall and precision of a room segmentation against a ground-truth image, with the metric
// of Bormann et al. (ICRA 2016) as ipa_room_segmentation computes it (room_segmentation.h, scoreSegmentation()).
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/room_segmentation.h"
#include "tool_common.h"

using namespace semantic_places;

namespace
{
/// A segmentation image as room ids: 1-channel 8/16-bit = the ids themselves; colour = one id per distinct non-black
/// colour (so that coloured outputs of other tools, e.g. ipa's, can be scored too).
bool readSegmentation(const std::string& path, cv::Mat* ids, std::string* error)
{
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty())
  {
    *error = path + ": cannot read the image (missing or not an image)";
    return false;
  }
  if (img.channels() == 1 && (img.depth() == CV_8U || img.depth() == CV_16U))
  {
    img.convertTo(*ids, CV_32SC1);
    return true;
  }
  if ((img.channels() == 3 || img.channels() == 4) && img.depth() == CV_8U)
  {
    *ids = cv::Mat::zeros(img.size(), CV_32SC1);
    std::map<uint32_t, int32_t> colour_id;
    for (int r = 0; r < img.rows; ++r)
    {
      const uchar* p = img.ptr<uchar>(r);
      for (int c = 0; c < img.cols; ++c, p += img.channels())
      {
        const uint32_t key = (uint32_t(p[2]) << 16) | (uint32_t(p[1]) << 8) | p[0];
        if (key == 0)
        {
          continue;
        }
        auto it = colour_id.emplace(key, static_cast<int32_t>(colour_id.size() + 1)).first;
        ids->at<int32_t>(r, c) = it->second;
      }
    }
    return true;
  }
  *error = path + ": unsupported image type (expected a 1-channel 8/16-bit id image or an 8-bit colour image)";
  return false;
}
}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args(
      "evaluate_segmentation",
      "Scores a room segmentation against ground truth with Bormann et al.'s (ICRA 2016) recall and precision:\n"
      "ground-truth rooms are the 8-connected regions of grey > 250 in --gt; for each GT room the segment that\n"
      "overlaps it most, recall = mean(overlap / room size); for each segment the GT room that overlaps it most,\n"
      "precision = mean(overlap / segment size); regions of --min-region cells or fewer are dropped first. The\n"
      "pooled variants divide summed overlaps by summed sizes (ipa's *_macro).");
  args.option("gt", "G.png", "ground-truth segmentation image (required)");
  args.option("seg", "S.png", "segmentation: room-id image (segment_rooms --labels) or colour image (required)");
  args.option("min-region", "N", "ignore regions of N cells or fewer", "100");
  args.option("out", "FILE", "also write the JSON result to FILE");
  args.flag("json", "print JSON instead of text");
  int exit_code = tools::EXIT_OK;
  if (!args.parse(argc, argv, &exit_code))
  {
    return exit_code;
  }
  const auto bad = [](const std::string& message)
  {
    std::cerr << "evaluate_segmentation: error: " << message << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  if (!args.has("gt") || !args.has("seg"))
  {
    std::cerr << "evaluate_segmentation: error: --gt and --seg are required\n\n";
    args.printUsage(std::cerr);
    return tools::EXIT_BAD_INPUT;
  }
  long long min_region = 0;
  if (!args.getInt("min-region", &min_region))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (min_region < 0)
  {
    return bad("--min-region must be >= 0");
  }
  const cv::Mat gt_grey = cv::imread(args.get("gt"), cv::IMREAD_GRAYSCALE);
  if (gt_grey.empty())
  {
    return bad(args.get("gt") + ": cannot read the image (missing or not an image)");
  }
  cv::Mat seg;
  std::string error;
  if (!readSegmentation(args.get("seg"), &seg, &error))
  {
    return bad(error);
  }
  SegmentationScore score;
  if (!scoreSegmentation(groundTruthRooms(gt_grey), seg, static_cast<int>(min_region), &score, &error))
  {
    return bad(args.get("gt") + " vs " + args.get("seg") + ": " + error);
  }
  const nlohmann::json j = {{"gt", args.get("gt")},
                            {"seg", args.get("seg")},
                            {"min_region", min_region},
                            {"gt_rooms", score.n_gt_rooms},
                            {"segments", score.n_segments},
                            {"recall", score.recall},
                            {"precision", score.precision},
                            {"recall_pooled", score.recall_pooled},
                            {"precision_pooled", score.precision_pooled}};
  if (args.has("out") && !writeFileAtomic(args.get("out"), j.dump(2) + "\n", &error))
  {
    std::cerr << "evaluate_segmentation: error: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (args.has("json"))
  {
    std::cout << j.dump(2) << "\n";
  }
  else
  {
    std::cout << std::fixed << std::setprecision(1) << "gt rooms " << score.n_gt_rooms << ", segments "
              << score.n_segments << "\nrecall    " << 100.0 * score.recall << " % (pooled "
              << 100.0 * score.recall_pooled << " %)\nprecision " << 100.0 * score.precision << " % (pooled "
              << 100.0 * score.precision_pooled << " %)\n";
  }
  return tools::EXIT_OK;
}
