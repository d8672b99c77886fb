// wheelset/wheelset.hpp — umbrella header: everything the library offers, stage by stage of the
// data flow (docs/architecture.md): profile files → io/ → profile/ → track/ → contact/ →
// en15302/ and motion/.
#pragma once

#include "wheelset/error.hpp"
#include "wheelset/scalar.hpp"
#include "wheelset/side.hpp"

#include "wheelset/profile/analytic_curve.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/en13674.hpp"
#include "wheelset/profile/en13715.hpp"
#include "wheelset/profile/instrument.hpp"
#include "wheelset/profile/noise.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/section.hpp"
#include "wheelset/profile/smoothing.hpp"
#include "wheelset/profile/smoothing_criterion.hpp"
#include "wheelset/profile/spline.hpp"
#include "wheelset/profile/standard.hpp"

#include "wheelset/io/any.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/format.hpp"
#include "wheelset/io/gensys.hpp"
#include "wheelset/io/miniprof.hpp"
#include "wheelset/io/normalise.hpp"
#include "wheelset/io/repair.hpp"
#include "wheelset/io/simpack.hpp"
#include "wheelset/io/vampire.hpp"
#include "wheelset/io/write.hpp"

#include "wheelset/track/centred_contact.hpp"
#include "wheelset/track/track.hpp"

#include "wheelset/contact/equations.hpp"
#include "wheelset/contact/functions.hpp"
#include "wheelset/contact/geometry.hpp"
#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/jump.hpp"
#include "wheelset/contact/refine.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/contact/tracker.hpp"

#include "wheelset/en15302/conicity.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/en15302/tsi.hpp"

#include "wheelset/motion/integrator.hpp"
#include "wheelset/motion/linear.hpp"
#include "wheelset/motion/rates.hpp"
#include "wheelset/motion/series.hpp"
#include "wheelset/motion/taylor.hpp"
#include "wheelset/motion/taylor_fit.hpp"  // the only header that includes ceres/ceres.h
