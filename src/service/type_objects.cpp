// Registers the TypeObjects of every IDL file of the service layer.
//
// Fast DDS 2.9's TypeObjectFactory is not safe against concurrent use: a DDS
// receive thread that discovers a remote writer builds its dynamic type
// (adding sequence identifiers to the factory) while the application thread
// may be registering the same file's TypeObjects on first construction of a
// generated type. That race crashed vertebra-server at start-up when clients
// were already running. Node::Create therefore registers everything once,
// before its participant exists.
#include "vertebra/idl/EchoTypeObject.h"
#include "vertebra/idl/IkTypeObject.h"
#include "vertebra/idl/JointTrajectoryTypeObject.h"
#include "vertebra/idl/PlanTypeObject.h"
#include "vertebra/idl/ServiceCommonTypeObject.h"

#include <mutex>

namespace vertebra::service::detail {

void RegisterAllTypeObjects() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerServiceCommonTypes();
    registerEchoTypes();
    registerPlanTypes();
    registerIkTypes();
    registerJointTrajectoryTypes();
  });
}

}  // namespace vertebra::service::detail
