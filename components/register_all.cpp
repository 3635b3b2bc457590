// Registers every component type of the control stack, once. The Python module and the tests call it.
// Test equipment (the fault proxy, the sample components) is offered as a module that a deployment Imports.
#include "register_all.hpp"

#include <mutex>

#include "runtime/factory.hpp"

#ifdef SAFEDOOR_HAS_FRI
#include "fri/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_FAULT_PROXY
#include "fault_proxy/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_CONTROLLERS
#include "controllers/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_LWR_SIM
#include "lwr_sim/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_DIAGNOSTICS
#include "diagnostics/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_VIDEO
#include "video/register.hpp"
#endif
#ifdef SAFEDOOR_HAS_SAMPLES
#include "samples/register.hpp"
#endif

namespace safedoor {

void register_all_components() {
  static std::once_flag once;
  std::call_once(once, [] {
#ifdef SAFEDOOR_HAS_FRI
    fri::register_components();
#endif
#ifdef SAFEDOOR_HAS_FAULT_PROXY
    // Test equipment: only a deployment that Imports it (door_sim_faults.xml) registers the fault proxy.
    ComponentFactory::instance().offer_module("safedoor_fault_proxy", {"UdpFaultProxy"}, faults::register_components);
#endif
#ifdef SAFEDOOR_HAS_CONTROLLERS
    control::register_components();
#endif
#ifdef SAFEDOOR_HAS_LWR_SIM
    sim::register_components();
#endif
#ifdef SAFEDOOR_HAS_DIAGNOSTICS
    diag::register_components();
#endif
#ifdef SAFEDOOR_HAS_VIDEO
    video::register_components();
#endif
#ifdef SAFEDOOR_HAS_SAMPLES
    // Test equipment: the sample deployment (samples/sample_counter.xml) and the runtime's tests Import it.
    samples::offer_module();
#endif
  });
}

}  // namespace safedoor
