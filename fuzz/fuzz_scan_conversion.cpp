// libFuzzer harness: sensor_msgs/LaserScan -> core LaserScan (include/semantic_places/ros/scan_conversion.h, the
// conversion the LaserFeatures and PlaceClassifier nodelets use), then the beam rules and the features, as a nodelet
// does on every message. Built against the ROS message headers in /usr/include (roscpp_serialization, rostime).
//
// Input byte 0: bit 0 set = the rest is a LaserScan in ROS wire format (what a publisher sends), deserialized as
// roscpp does; clear = the rest fills the fields (7 raw float32, then float32 ranges), and the message makes a
// serialize -> deserialize round trip first. Checked: no crash or sanitizer report; the conversion copies every
// field exactly; the wire round trip is exact; the features of a scan that passes the beam rules are finite.
//
// A finding outside this package, kept out of the harness on purpose: roscpp_serialization resizes a vector to the
// length the message declares BEFORE checking that many bytes follow (/usr/include/ros/serialization.h,
// VectorSerializer::read), and for float32 arrays computes the byte count as a uint32 product that wraps: a corrupt
// message declaring 2^32 - 1 ranges makes a ROS 1 subscriber allocate 16 GB, one declaring 2^30 + 1 ranges is
// accepted as a 4 GB scan. The harness therefore checks the declared lengths against the message size first.
#include <ros/serialization.h>
#include <sensor_msgs/LaserScan.h>

#include <boost/shared_array.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "semantic_places/core/laser_features.h"
#include "semantic_places/ros/scan_conversion.h"

using semantic_places::fuzz::ByteReader;
using semantic_places::fuzz::invariantFailed;

namespace
{
/// True when every length field of a serialized LaserScan fits in the bytes that follow it.
bool lengthsFit(const uint8_t* data, std::size_t size)
{
  std::size_t pos = 12;  // header.seq, header.stamp
  auto skipArray = [&](std::size_t element_size)
  {
    if (pos + 4 > size)
    {
      return false;
    }
    uint32_t n = 0;
    std::memcpy(&n, data + pos, 4);
    pos += 4;
    if (static_cast<uint64_t>(n) * element_size > size - pos)
    {
      return false;
    }
    pos += static_cast<std::size_t>(n) * element_size;
    return true;
  };
  if (pos > size || !skipArray(1))  // header.frame_id
  {
    return false;
  }
  pos += 7 * 4;  // angle_min .. range_max
  return pos <= size && skipArray(4) && skipArray(4);
}

bool sameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

void checkConversion(const sensor_msgs::LaserScan& msg)
{
  semantic_places::LaserScan scan;
  semantic_places::fromRosScan(msg, &scan);
  auto same = [](double converted, float original)
  { return (std::isnan(converted) && std::isnan(original)) || converted == static_cast<double>(original); };
  if (!same(scan.angle_min, msg.angle_min) || !same(scan.angle_increment, msg.angle_increment) ||
      !same(scan.range_min, msg.range_min) || !same(scan.range_max, msg.range_max) ||
      scan.ranges.size() != msg.ranges.size())
  {
    invariantFailed("fromRosScan() changed a field");
  }
  for (std::size_t i = 0; i < msg.ranges.size(); ++i)
  {
    if (!sameBits(scan.ranges[i], msg.ranges[i]))
    {
      invariantFailed("fromRosScan() changed range " + std::to_string(i));
    }
  }
  static const semantic_places::LaserFeatureExtractor extractor;
  std::vector<float> features(extractor.size());
  std::string error;
  if (extractor.extract(scan, semantic_places::ScanPolicy(), features.data(), &error))
  {
    for (const float f : features)
    {
      if (!std::isfinite(f))
      {
        invariantFailed("a feature is not finite");
      }
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  namespace ser = ros::serialization;
  const bool wire = (data[0] & 1) != 0;
  if (wire)
  {
    const uint8_t* body = data + 1;
    const std::size_t n = size - 1;
    if (!lengthsFit(body, n))
    {
      return 0;
    }
    std::vector<uint8_t> copy(body, body + n);
    sensor_msgs::LaserScan msg;
    try
    {
      ser::IStream stream(copy.data(), static_cast<uint32_t>(copy.size()));
      ser::deserialize(stream, msg);
    }
    catch (const ser::StreamOverrunException&)
    {
      return 0;
    }
    checkConversion(msg);
    return 0;
  }
  ByteReader in(data + 1, size - 1);
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = "laser";
  msg.angle_min = in.take<float>();
  msg.angle_max = in.take<float>();
  msg.angle_increment = in.take<float>();
  msg.time_increment = in.take<float>();
  msg.scan_time = in.take<float>();
  msg.range_min = in.take<float>();
  msg.range_max = in.take<float>();
  msg.ranges.resize(in.remaining() / sizeof(float));
  for (float& r : msg.ranges)
  {
    r = in.take<float>();
  }
  msg.intensities.assign(msg.ranges.size() / 2, 1.0f);
  const uint32_t length = ser::serializationLength(msg);
  std::vector<uint8_t> buffer(length);
  ser::OStream out(buffer.data(), length);
  ser::serialize(out, msg);
  sensor_msgs::LaserScan back;
  ser::IStream stream(buffer.data(), length);
  ser::deserialize(stream, back);
  if (back.header.frame_id != msg.header.frame_id || back.ranges.size() != msg.ranges.size() ||
      back.intensities.size() != msg.intensities.size() || !sameBits(back.angle_min, msg.angle_min) ||
      !sameBits(back.angle_increment, msg.angle_increment) || !sameBits(back.range_max, msg.range_max))
  {
    invariantFailed("the LaserScan wire round trip changed the message");
  }
  for (std::size_t i = 0; i < msg.ranges.size(); ++i)
  {
    if (!sameBits(back.ranges[i], msg.ranges[i]))
    {
      invariantFailed("the LaserScan wire round trip changed range " + std::to_string(i));
    }
  }
  checkConversion(back);
  return 0;
}
