// One point of a study: see run_point.hpp.
#include "studies/run_point.hpp"

namespace demlab::studies {

std::string status_name(const PointOutcome& o, StatusNames names) {
    switch (o.status) {
    case PointStatus::ok:
        return "ok";
    case PointStatus::numerical_error:
        if (names == StatusNames::by_kind) {
            if (o.kind == NumericalKind::blow_up || o.kind == NumericalKind::energy_growth)
                return "blow-up";
            if (o.kind == NumericalKind::newton) return "newton";
        }
        return "numerical-error";
    case PointStatus::non_finite:
        return "non-finite";
    case PointStatus::unstable:
        return "unstable";
    case PointStatus::unsupported:
        return "unsupported";
    case PointStatus::episode_mismatch:
        return "episodes";
    case PointStatus::no_separation:
        return "no-separation";
    }
    return "?";
}

PointOutcome run_guarded(const std::function<void(PointOutcome&)>& body) {
    PointOutcome o;
    try {
        body(o);
    } catch (const NumericalError& e) {
        o.fail(PointStatus::numerical_error, e.what());
        o.kind = e.kind();
    } catch (const InputError& e) {
        o.fail(PointStatus::unsupported, e.what());
    }
    return o;
}

PointOutcome run_point(const Scene& scene, const dem::Options& opt, Result& out,
                       const dem::StepObserver& observe) {
    return run_guarded([&](PointOutcome&) {
        out = observe ? dem::run(scene, opt, observe) : dem::run(scene, opt);
    });
}

} // namespace demlab::studies
