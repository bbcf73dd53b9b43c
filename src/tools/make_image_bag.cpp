// make_image_bag: writes frames of a video or a list of images (read with OpenCV) into a ROS bag as
// sensor_msgs/Image (bgr8) on /camera/image_raw with a matching sensor_msgs/CameraInfo on /camera/camera_info, at a
// fixed rate and fixed stamps, for the ObjectDetector rostest and for trying detectors on your own footage.
// Nothing is copied into the repository: the rostest writes its bag from Debian's opencv-doc at test time.
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "tool_common.h"

using semantic_places::tools::ArgParser;
namespace tools = semantic_places::tools;
namespace fs = std::filesystem;

int main(int argc, char** argv)
{
  ArgParser args("make_image_bag",
                 "Writes frames of a video file or of image files into a ROS bag: /camera/image_raw "
                 "(sensor_msgs/Image, bgr8) and /camera/camera_info, fixed stamps from --start-time at --rate.");
  args.option("input", "FILE", "a video (e.g. vtest.avi) or image files, in order", "", true, true);
  args.option("out", "BAG", "bag to write (atomically)", "", false, true);
  args.option("frames", "N", "frames to write (0 = all)", "0");
  args.option("every", "K", "take every K-th frame of a video", "1");
  args.option("rate", "HZ", "frame rate of the stamps", "10");
  args.option("width", "PX", "resize to this width keeping the aspect ratio (0 = original)", "0");
  args.option("hfov", "DEG", "horizontal field of view for the camera_info intrinsics", "60");
  args.option("frame-id", "NAME", "frame_id of the images (an optical frame, REP 103)", "camera_optical");
  args.option("start-time", "S", "stamp of the first frame, seconds", "1000");
  if (int code = 0; !args.parse(argc, argv, &code))
  {
    return code;
  }
  long long frames = 0, every = 0, width = 0;
  double rate = 0, hfov = 0, start = 0;
  if (!args.getInt("frames", &frames) || !args.getInt("every", &every) || !args.getInt("width", &width) ||
      !args.getDouble("rate", &rate) || !args.getDouble("hfov", &hfov) || !args.getDouble("start-time", &start))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (frames < 0 || every < 1 || width < 0 || !(rate > 0) || !(hfov > 0 && hfov < 180) || !(start > 0))
  {
    std::cerr << "make_image_bag: need --frames >= 0, --every >= 1, --width >= 0, --rate > 0, 0 < --hfov < 180, "
                 "--start-time > 0\n";
    return tools::EXIT_BAD_INPUT;
  }
  const std::vector<std::string> inputs = args.getAll("input");
  std::vector<cv::Mat> images;
  auto want_more = [&]() { return frames == 0 || static_cast<long long>(images.size()) < frames; };
  for (const std::string& in : inputs)
  {
    if (!fs::exists(in))
    {
      std::cerr << "make_image_bag: " << in << ": no such file\n";
      return tools::EXIT_BAD_INPUT;
    }
    cv::Mat img = cv::imread(in, cv::IMREAD_COLOR);
    if (!img.empty())
    {
      if (want_more())
      {
        images.push_back(img);
      }
      continue;
    }
    cv::VideoCapture cap(in);
    if (!cap.isOpened())
    {
      std::cerr << "make_image_bag: " << in << ": neither an image nor a video OpenCV can read\n";
      return tools::EXIT_BAD_INPUT;
    }
    cv::Mat f;
    for (long long k = 0; want_more() && cap.read(f); ++k)
    {
      if (k % every == 0)
      {
        images.push_back(f.clone());
      }
    }
  }
  if (images.empty())
  {
    std::cerr << "make_image_bag: " << inputs.front() << ": no frame could be read\n";
    return tools::EXIT_BAD_INPUT;
  }
  const std::string out = args.get("out");
  const std::string tmp = out + ".tmp." + std::to_string(::getpid());
  cv::Size written;
  try
  {
    rosbag::Bag bag(tmp, rosbag::bagmode::Write);
    for (std::size_t i = 0; i < images.size(); ++i)
    {
      cv::Mat img = images[i];
      if (width > 0 && img.cols != width)
      {
        cv::resize(
            img, img,
            cv::Size(static_cast<int>(width), static_cast<int>(std::lround(img.rows * double(width) / img.cols))), 0, 0,
            cv::INTER_AREA);
      }
      written = img.size();
      const ros::Time stamp(start + static_cast<double>(i) / rate);
      sensor_msgs::Image msg;
      msg.header.stamp = stamp;
      msg.header.seq = static_cast<uint32_t>(i);
      msg.header.frame_id = args.get("frame-id");
      msg.width = static_cast<uint32_t>(img.cols);
      msg.height = static_cast<uint32_t>(img.rows);
      msg.encoding = "bgr8";
      msg.step = static_cast<uint32_t>(img.cols * 3);
      msg.data.resize(static_cast<std::size_t>(img.rows) * msg.step);
      for (int r = 0; r < img.rows; ++r)
      {
        std::copy(img.ptr<uint8_t>(r), img.ptr<uint8_t>(r) + msg.step, msg.data.begin() + r * msg.step);
      }
      sensor_msgs::CameraInfo info;
      info.header = msg.header;
      info.width = msg.width;
      info.height = msg.height;
      info.distortion_model = "plumb_bob";
      info.D.assign(5, 0.0);
      const double f = 0.5 * img.cols / std::tan(0.5 * hfov * M_PI / 180.0);
      info.K = {f, 0.0, 0.5 * (img.cols - 1), 0.0, f, 0.5 * (img.rows - 1), 0.0, 0.0, 1.0};
      info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      info.P = {f, 0.0, 0.5 * (img.cols - 1), 0.0, 0.0, f, 0.5 * (img.rows - 1), 0.0, 0.0, 0.0, 1.0, 0.0};
      bag.write("/camera/image_raw", stamp, msg);
      bag.write("/camera/camera_info", stamp, info);
    }
    bag.close();
  }
  catch (const std::exception& e)
  {
    std::error_code ec;
    fs::remove(tmp, ec);
    std::cerr << "make_image_bag: " << out << ": " << e.what() << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec)
  {
    fs::remove(tmp, ec);
    std::cerr << "make_image_bag: " << out << ": cannot rename the temporary bag\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::cout << "make_image_bag: wrote " << images.size() << " frames (" << written.width << " x " << written.height
            << ") to " << out << std::endl;
  return tools::EXIT_OK;
}
