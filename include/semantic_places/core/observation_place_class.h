/**
 * @file observation_place_class.h
 * @brief CObservationPlaceClass: an MRPT observation carrying the place classifier's output (a hard label or
 *        per-class probabilities) for the semantic observation model of CSemanticGridMap2D (semantic_grid_map.h).
 *
 * An observation with no label (-1) and no probabilities carries no class information; CSemanticGridMap2D then
 * applies only the occupancy prior p(x_t | m) of Rottmann et al. Eq. 5 (the "odometry only" filter of their Fig. 7).
 */
#ifndef SEMANTIC_PLACES_CORE_OBSERVATION_PLACE_CLASS_H
#define SEMANTIC_PLACES_CORE_OBSERVATION_PLACE_CLASS_H

#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <vector>

namespace semantic_places
{
/// The place classifier's output as an MRPT observation (class indices in the order of the map's classes).
class CObservationPlaceClass : public mrpt::obs::CObservation
{
  DEFINE_SERIALIZABLE(CObservationPlaceClass, semantic_places)

public:
  CObservationPlaceClass() = default;

  int32_t label = -1;                 ///< hard label (class index), used when probabilities is empty; -1 = none
  std::vector<double> probabilities;  ///< per-class probabilities (soft observation), or empty
  mrpt::poses::CPose3D sensorPose;    ///< pose of the classified sensor on the robot (the laser)

  /// True when the observation carries class information for k classes (a label in [0, k) or k probabilities).
  bool hasClassInformation(std::size_t k) const;

  using mrpt::obs::CObservation::getSensorPose;
  using mrpt::obs::CObservation::setSensorPose;
  void getSensorPose(mrpt::poses::CPose3D& out_sensor_pose) const override
  {
    out_sensor_pose = sensorPose;
  }
  void setSensorPose(const mrpt::poses::CPose3D& new_sensor_pose) override
  {
    sensorPose = new_sensor_pose;
  }
  void getDescriptionAsText(std::ostream& o) const override;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_OBSERVATION_PLACE_CLASS_H
