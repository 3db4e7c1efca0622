#pragma once
// The editor's services: work that runs beside the UI (importing and meshing a
// surface, compiling the design, the optimization job), the motors, and the log.
// Each takes copies of the design and hands back values or immutable snapshots
// (STYLE.md 10); panels get the services they use, never the Editor.
// One service a header (ui/services/); this header includes them all.
#include "ui/services/calibration.hpp"
#include "ui/services/design_compiler.hpp"
#include "ui/services/log.hpp"
#include "ui/services/meshing.hpp"
#include "ui/services/motors.hpp"
#include "ui/services/optimization.hpp"
#include "ui/services/stand.hpp"
#include "ui/services/sweep_view.hpp"
#include "ui/services/tracking.hpp"
