#include "semantic_places/core/observation_place_class.h"

#include <mrpt/serialization/CArchive.h>
#include <mrpt/serialization/stl_serialization.h>

#include <ostream>

namespace semantic_places
{
IMPLEMENTS_SERIALIZABLE(CObservationPlaceClass, mrpt::obs::CObservation, semantic_places)

bool CObservationPlaceClass::hasClassInformation(std::size_t k) const
{
  if (!probabilities.empty())
    return probabilities.size() == k;
  return label >= 0 && static_cast<std::size_t>(label) < k;
}

uint8_t CObservationPlaceClass::serializeGetVersion() const
{
  return 0;
}

void CObservationPlaceClass::serializeTo(mrpt::serialization::CArchive& out) const
{
  out << label << probabilities << sensorPose << timestamp << sensorLabel;
}

void CObservationPlaceClass::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
  switch (version)
  {
    case 0:
      in >> label >> probabilities >> sensorPose >> timestamp >> sensorLabel;
      break;
    default:
      MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
  }
}

void CObservationPlaceClass::getDescriptionAsText(std::ostream& o) const
{
  CObservation::getDescriptionAsText(o);
  o << "Place class observation: label " << label << ", " << probabilities.size() << " probabilities";
  for (double p : probabilities)
    o << ' ' << p;
  o << "\nSensor pose: " << sensorPose << "\n";
}

}  // namespace semantic_places
