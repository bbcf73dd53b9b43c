// Object detectors on real images from Debian's opencv-doc (messi5.jpg, vtest.avi) and opencv-data (the cascades),
// on a generated blank wall, and the geometry (bearing, range from depth) and class-to-type mapping.
#include <gtest/gtest.h>
#include <semantic_places/core/object_detector.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

namespace semantic_places
{
namespace
{
const std::string DOC_DATA = "/usr/share/doc/opencv-doc/examples/data/";
const std::string CASCADES = "/usr/share/opencv4/haarcascades/";

bool exists(const std::string& path)
{
  return std::ifstream(path).good();
}

std::unique_ptr<ObjectDetector> cascade(const std::string& file, const std::string& cls)
{
  CascadeSettings s;
  s.file = CASCADES + file;
  s.detector_class = cls;
  std::unique_ptr<ObjectDetector> d;
  std::string err;
  EXPECT_TRUE(CascadeDetector::create(s, &d, &err)) << err;
  return d;
}

// A plain painted wall as a camera sees it: a smooth illumination gradient, sensor noise, a skirting board.
cv::Mat blankWall()
{
  cv::Mat img(480, 640, CV_8UC3);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int v = 0; v < img.rows; ++v)
  {
    for (int u = 0; u < img.cols; ++u)
    {
      const double base = 170.0 + 30.0 * u / img.cols - 20.0 * v / img.rows;
      const double g = v > 440 ? 90.0 : base;
      const double n = noise(rng);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(g - 8 + n), cv::saturate_cast<uchar>(g + n),
                                          cv::saturate_cast<uchar>(g + 5 + n));
    }
  }
  return img;
}

TEST(CameraGeometry, BearingIsCounterClockwiseFromTheOpticalAxis)
{
  CameraIntrinsics c;
  c.fx = 500.0;
  c.fy = 500.0;
  c.cx = 320.0;
  c.cy = 240.0;
  EXPECT_DOUBLE_EQ(bearingOfColumn(320.0, c), 0.0);
  EXPECT_NEAR(bearingOfColumn(820.0, c), -M_PI / 4, 1e-12) << "right of the centre is clockwise (negative)";
  EXPECT_NEAR(bearingOfColumn(-180.0, c), M_PI / 4, 1e-12);
  const CameraIntrinsics f = CameraIntrinsics::fromFieldOfView(640, 480, M_PI / 2);
  EXPECT_NEAR(f.fx, 320.0, 1e-9);
  EXPECT_NEAR(f.cx, 319.5, 1e-12);
}

TEST(CameraGeometry, RangeIsTheMedianDepthOfTheBoxCentre)
{
  CameraIntrinsics c;
  c.fx = 100.0;
  c.fy = 100.0;
  c.cx = 100.0;
  c.cy = 50.0;
  cv::Mat depth(100, 300, CV_32FC1, cv::Scalar(2.0f));
  depth(cv::Rect(90, 40, 4, 20)).setTo(std::nanf(""));  // holes are ignored
  depth.at<float>(50, 100) = 9.0f;                      // one outlier does not move the median
  EXPECT_NEAR(rangeFromDepth(depth, cv::Rect(80, 30, 40, 40), c), 2.0, 1e-6);
  // Box centred one focal length right of cx: horizontal distance z * sqrt(2).
  EXPECT_NEAR(rangeFromDepth(depth, cv::Rect(180, 30, 40, 40), c), 2.0 * std::sqrt(2.0), 1e-6);
  cv::Mat mm(100, 300, CV_16UC1, cv::Scalar(1500));
  EXPECT_NEAR(rangeFromDepth(mm, cv::Rect(80, 30, 40, 40), c), 1.5, 1e-6);
  EXPECT_TRUE(std::isnan(rangeFromDepth(cv::Mat(), cv::Rect(80, 30, 40, 40), c)));
  EXPECT_TRUE(std::isnan(rangeFromDepth(cv::Mat(100, 300, CV_32FC1, cv::Scalar(0.0f)), cv::Rect(0, 0, 9, 9), c)));
}

TEST(ObjectTypeMap, MapsDetectorClassesToObjectTypes)
{
  ObjectTypeMap m;
  std::string err;
  ASSERT_TRUE(ObjectTypeMap::parse("{keep_unmapped: false, classes: {tv: monitor, tvmonitor: monitor, cat: ~}}", "<t>",
                                   &m, &err))
      << err;
  EXPECT_EQ(m.typeOf("tv"), "monitor");
  EXPECT_EQ(m.typeOf("tvmonitor"), "monitor");
  EXPECT_EQ(m.typeOf("cat"), "");
  EXPECT_EQ(m.typeOf("chair"), "");
  m.setKeepUnmapped(true);
  EXPECT_EQ(m.typeOf("chair"), "chair");
  EXPECT_FALSE(ObjectTypeMap::parse("{clases: {}}", "objects.yaml", &m, &err));
  EXPECT_NE(err.find("objects.yaml"), std::string::npos);
  EXPECT_NE(err.find("clases"), std::string::npos);
  EXPECT_FALSE(ObjectTypeMap::load("/nonexistent/objects.yaml", &m, &err));
  EXPECT_NE(err.find("/nonexistent/objects.yaml"), std::string::npos);
}

TEST(ObjectDetectors, ErrorsNameTheMissingOrBadFile)
{
  std::unique_ptr<ObjectDetector> d;
  std::string err;
  CascadeSettings cs;
  cs.file = "/nonexistent/face.xml";
  EXPECT_FALSE(CascadeDetector::create(cs, &d, &err));
  EXPECT_NE(err.find("/nonexistent/face.xml"), std::string::npos) << err;
  const std::string junk = testing::TempDir() + "not_a_cascade.xml";
  std::ofstream(junk) << "<?xml version=\"1.0\"?>\n<opencv_storage><x>1</x></opencv_storage>\n";
  cs.file = junk;
  EXPECT_FALSE(CascadeDetector::create(cs, &d, &err));
  EXPECT_NE(err.find(junk), std::string::npos) << err;

  DnnSettings ds;
  ds.model = "/nonexistent/yolov3.weights";
  ds.config = "/nonexistent/yolov3.cfg";
  EXPECT_FALSE(DnnDetector::create(ds, &d, &err));
  EXPECT_NE(err.find("/nonexistent/yolov3.weights"), std::string::npos) << err;
  ds.model = junk;  // readable, but its config and class names are missing
  EXPECT_FALSE(DnnDetector::create(ds, &d, &err));
  EXPECT_NE(err.find("/nonexistent/yolov3.cfg"), std::string::npos) << err;
  ds.config = "";
  ds.class_names = "/nonexistent/coco.names";
  EXPECT_FALSE(DnnDetector::create(ds, &d, &err));
  EXPECT_NE(err.find("/nonexistent/coco.names"), std::string::npos) << err;
  const std::string names = testing::TempDir() + "names.txt";
  std::ofstream(names) << "person\nbicycle\r\n";
  std::vector<std::string> list;
  ASSERT_TRUE(readClassNames(names, &list, &err)) << err;
  EXPECT_EQ(list, (std::vector<std::string>{"person", "bicycle"}));
  ds.class_names = names;  // the model file itself is not a network
  EXPECT_FALSE(DnnDetector::create(ds, &d, &err));
  EXPECT_NE(err.find(junk), std::string::npos) << err;
}

TEST(ObjectDetectors, DefaultCascadesAreTheFourPersonTypesOfOpencvData)
{
  const auto list = defaultCascades();
  ASSERT_EQ(list.size(), 4u);
  EXPECT_EQ(list[0].detector_class, "frontal_face");
  EXPECT_EQ(list[3].detector_class, "upper_body");
  for (const auto& s : list)
  {
    if (!exists(s.file))
    {
      GTEST_SKIP() << s.file << " missing (Debian package opencv-data)";
    }
    std::unique_ptr<ObjectDetector> d;
    std::string err;
    EXPECT_TRUE(CascadeDetector::create(s, &d, &err)) << err;
  }
}

TEST(ObjectDetectors, FindsTheFacesInMessi5)
{
  const std::string path = DOC_DATA + "messi5.jpg";
  if (!exists(path) || !exists(CASCADES + "haarcascade_frontalface_default.xml"))
  {
    GTEST_SKIP() << path << " or the frontal face cascade missing (Debian packages opencv-doc, opencv-data)";
  }
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  DetectorSet set;
  set.add(cascade("haarcascade_frontalface_default.xml", "frontal_face"));
  ObjectTypeMap map;
  map.add("frontal_face", "face");
  set.setTypeMap(map);
  std::vector<VisualDetection> found;
  std::string err;
  ASSERT_TRUE(set.detect(img, CameraIntrinsics(), cv::Mat(), &found, &err)) << err;
  // Two players' faces, in the upper half of the picture, 20-100 px wide.
  ASSERT_GE(found.size(), 2u);
  EXPECT_LE(found.size(), 3u);
  for (const auto& d : found)
  {
    EXPECT_EQ(d.type, "face");
    EXPECT_LT(d.box.y + d.box.height / 2, img.rows / 2);
    EXPECT_GE(d.box.width, 20);
    EXPECT_LE(d.box.width, 100);
    EXPECT_GT(d.score, 0.0);
    EXPECT_LT(d.score, 1.0);
    EXPECT_LT(std::fabs(d.bearing), 0.53) << "within the assumed 60 deg field of view";
    EXPECT_TRUE(std::isnan(d.range)) << "no depth image";
  }
}

TEST(ObjectDetectors, FindsBodiesInMessi5)
{
  const std::string path = DOC_DATA + "messi5.jpg";
  if (!exists(path) || !exists(CASCADES + "haarcascade_upperbody.xml"))
  {
    GTEST_SKIP() << path << " or the upper body cascade missing (Debian packages opencv-doc, opencv-data)";
  }
  const cv::Mat img = cv::imread(path);
  std::vector<VisualDetection> found;
  std::string err;
  ASSERT_TRUE(cascade("haarcascade_upperbody.xml", "upper_body")->detect(img, &found, &err)) << err;
  EXPECT_GE(found.size(), 1u) << "the players' upper bodies";
}

TEST(ObjectDetectors, FindsPedestriansInVtestFrames)
{
  const std::string path = DOC_DATA + "vtest.avi";
  if (!exists(path))
  {
    GTEST_SKIP() << path << " missing (Debian package opencv-doc)";
  }
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened()) << path;
  std::unique_ptr<ObjectDetector> hog;
  std::string err;
  ASSERT_TRUE(HogPeopleDetector::create(HogSettings(), &hog, &err)) << err;
  int frames_with_people = 0;
  std::size_t total = 0;
  cv::Mat frame;
  for (int k = 0; k < 100 && cap.read(frame); ++k)
  {
    if (k % 25 != 0)
    {
      continue;  // frames 0, 25, 50, 75
    }
    std::vector<VisualDetection> found;
    ASSERT_TRUE(hog->detect(frame, &found, &err)) << err;
    frames_with_people += found.empty() ? 0 : 1;
    total += found.size();
    for (const auto& d : found)
    {
      EXPECT_GT(d.box.height, d.box.width) << "people are upright boxes";
      EXPECT_EQ(d.detector_class, "hog_person");
    }
  }
  EXPECT_EQ(frames_with_people, 4);
  EXPECT_LE(total, 4u * 8u) << "a handful of pedestrians per frame, not clutter";
}

TEST(ObjectDetectors, NoFalseFacesOrPeopleOnABlankWall)
{
  if (!exists(CASCADES + "haarcascade_frontalface_default.xml"))
  {
    GTEST_SKIP() << "opencv-data cascades missing";
  }
  const cv::Mat wall = blankWall();
  std::string err;
  for (const auto& s : defaultCascades())
  {
    std::unique_ptr<ObjectDetector> d;
    ASSERT_TRUE(CascadeDetector::create(s, &d, &err)) << err;
    std::vector<VisualDetection> found;
    ASSERT_TRUE(d->detect(wall, &found, &err)) << err;
    EXPECT_TRUE(found.empty()) << s.detector_class << " on a blank wall";
  }
  std::unique_ptr<ObjectDetector> hog;
  ASSERT_TRUE(HogPeopleDetector::create(HogSettings(), &hog, &err)) << err;
  std::vector<VisualDetection> found;
  ASSERT_TRUE(hog->detect(wall, &found, &err)) << err;
  EXPECT_TRUE(found.empty());
  EXPECT_FALSE(hog->detect(cv::Mat(), &found, &err)) << "an empty image is an error, not a crash";
}

}  // namespace
}  // namespace semantic_places
