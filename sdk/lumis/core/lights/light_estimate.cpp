#include <lumis/core/lights/light_estimate.hpp>

namespace lumis {

const char* toString(RejectionReason reason)
{
    switch (reason) {
    case RejectionReason::Reflection: return "reflection";
    case RejectionReason::Glare: return "glare";
    case RejectionReason::Uncertain: return "uncertain";
    case RejectionReason::Weak: return "weak";
    case RejectionReason::TooMany: return "too_many";
    case RejectionReason::Suppressed: return "suppressed";
    }
    return "?";
}

const char* toString(LightPlacement placement)
{
    switch (placement) {
    case LightPlacement::None: return "none";
    case LightPlacement::Pinned: return "pinned";
    case LightPlacement::Mesh: return "mesh";
    case LightPlacement::Plane: return "plane";
    }
    return "?";
}

} // namespace lumis
