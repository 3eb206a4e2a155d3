// rotational::Model: components, connections, validation and assembly into nodes.
#include "detail/rotational_assembly.hpp"

#include <phm/dynamics/detail/component_fields.hpp>

#include <phm/core.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <bit>
#include <numeric>
#include <sstream>
#include <tuple>

namespace phm::dynamics::rotational {

namespace detail {

void check_finite(std::string_view component, std::string_view key, double value) {
  if (!std::isfinite(value)) phm::detail::raise<invalid_argument>(component, ".", key, ": must be finite, got ", value);
}
void check_positive(std::string_view component, std::string_view key, double value) {
  if (!std::isfinite(value) || !(value > 0))
    phm::detail::raise<invalid_argument>(component, ".", key, ": must be positive, got ", value);
}
void check_non_negative(std::string_view component, std::string_view key, double value) {
  if (!std::isfinite(value) || value < 0)
    phm::detail::raise<invalid_argument>(component, ".", key, ": must be non-negative, got ", value);
}

void check_rule(std::string_view component, std::string_view key, double value, Rule rule) {
  switch (rule) {
    case Rule::finite: check_finite(component, key, value); break;
    case Rule::non_negative: check_non_negative(component, key, value); break;
    case Rule::positive: check_positive(component, key, value); break;
    case Rule::non_zero:
      if (!std::isfinite(value) || value == 0)
        phm::detail::raise<invalid_argument>(component, ".", key, ": must be finite and non-zero, got ", value);
      break;
    case Rule::at_least_one:
      if (!std::isfinite(value) || value < 1) phm::detail::raise<invalid_argument>(component, ".", key, ": must be >= 1, got ", value);
      break;
    case Rule::efficiency:
      if (!std::isfinite(value) || !(value > 0) || value > 1)
        phm::detail::raise<invalid_argument>(component, ".", key, ": mesh efficiency must be in (0, 1], got ", value);
      break;
  }
}

void Checker::table(std::string_view key, const TimeTable& table) const {
  if (table.empty()) phm::detail::raise<invalid_argument>(component, ".", key, ": must not be empty");
  if (table.front()[0] != 0)
    phm::detail::raise<invalid_argument>(component, ".", key, ": the first table row must be at speed 0, got ", table.front()[0]);
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!std::isfinite(table[i][0]) || !std::isfinite(table[i][1]) || table[i][1] < 0)
      phm::detail::raise<invalid_argument>(component, ".", key, "[", i, "]: table values must be finite and non-negative, got ",
                                           table[i][1]);
    if (i > 0 && !(table[i][0] > table[i - 1][0]))
      phm::detail::raise<invalid_argument>(component, ".", key, ": table speeds must increase, row ", i);
  }
}
void Checker::signal(std::string_view key, const Signal& s) const {
  if (!s.value) phm::detail::raise<invalid_argument>(component, ".", key, ": empty signal");
}

}  // namespace detail

void Spring::validate() const { detail::check_fields(*this); }
void Damper::validate() const { detail::check_fields(*this); }
void SpringDamper::validate() const { detail::check_fields(*this); }
void ElastoBacklash::validate() const { detail::check_fields(*this); }
void LossyGear::validate() const { detail::check_fields(*this); }
void QuadraticSpeedDependentTorque::validate() const { detail::check_fields(*this); }

Signal table_signal(TimeTable table) {
  struct TableBlock {
    TimeTable rows;
    double operator()(double t) const { return interpolate_time_table(rows, t, 0.0); }
    double next_kink(double after) const { return time_table_next_kink(rows, after); }
  };
  return Signal(TableBlock{std::move(table)});
}

// ---- Friction ---------------------------------------------------------------------------

Friction::Friction(BearingFriction b) : name(std::move(b.name)), kind(Kind::bearing), table(std::move(b.tau_pos)), peak(b.peak) {}
Friction::Friction(Brake b)
    : name(std::move(b.name)), kind(Kind::brake), table(std::move(b.mu_pos)), peak(b.peak), cgeo(b.cgeo),
      fn_max(b.fn_max), f_normalized(std::move(b.f_normalized)) {}
Friction::Friction(Clutch c)
    : name(std::move(c.name)), kind(Kind::clutch), table(std::move(c.mu_pos)), peak(c.peak), cgeo(c.cgeo),
      fn_max(c.fn_max), f_normalized(std::move(c.f_normalized)) {}
Friction::Friction(OneWayClutch c)
    : name(std::move(c.name)), kind(Kind::one_way_clutch), table(std::move(c.mu_pos)), peak(c.peak), cgeo(c.cgeo),
      fn_max(c.fn_max), f_normalized(std::move(c.f_normalized)) {}

namespace {
/// Linear interpolation/extrapolation of a (w, value) table with first w = 0 (MSL
/// Vectors.interpolate on the positive branch; one row = a constant).
double table_value(const TimeTable& table, double w) {
  if (table.size() == 1) return table.front()[1];
  std::size_t hi = 1;
  while (hi + 1 < table.size() && table[hi][0] < w) ++hi;
  const auto& p = table[hi - 1];
  const auto& q = table[hi];
  return p[1] + (q[1] - p[1]) * (w - p[0]) / (q[0] - p[0]);
}
}  // namespace

double Friction::normal(double t) const {
  if (kind == Kind::bearing) return 1.0;
  const double u = f_normalized(t);
  return u <= 0 ? 0.0 : cgeo * fn_max * u;
}
double Friction::sliding(double w_abs, double t) const { return normal(t) * table_value(table, w_abs); }
double Friction::breakaway(double t) const {
  constexpr double eps0 = 1e-4;  // MSL OneWayClutch: relative hysteresis of the breakaway torque
  if (kind == Kind::one_way_clutch) {
    const double n = normal(t);
    if (n <= 0) return eps0 * table_value(table, 0.0) * cgeo * fn_max;
    return std::max(peak, 1 + eps0) * n * table_value(table, 0.0);
  }
  return peak * normal(t) * table_value(table, 0.0);
}
void Friction::validate() const {
  // The field table of the public component this element was made from.
  switch (kind) {
    case Kind::bearing: detail::check_fields(BearingFriction{name, table, peak}); break;
    case Kind::brake: detail::check_fields(Brake{name, table, peak, cgeo, fn_max, f_normalized}); break;
    case Kind::clutch: detail::check_fields(Clutch{name, table, peak, cgeo, fn_max, f_normalized}); break;
    case Kind::one_way_clutch: detail::check_fields(OneWayClutch{name, table, peak, cgeo, fn_max, f_normalized}); break;
  }
}

// ---- Model --------------------------------------------------------------------------------

enum class ComponentKind { inertia, fixed, gear, planetary, friction, motion, force, lossy };

struct Model::Impl {
  struct Record {
    std::string name;
    ComponentKind kind;
    std::size_t index;                 // into the vector of its kind
    std::array<bool, 3> has_port{};    // slots 0 (a), 1 (b), 2 (support)
    std::array<std::string, 3> port_name;
  };
  std::vector<Record> records;
  std::vector<Inertia> inertias;
  std::vector<Fixed> fixeds;
  std::vector<IdealGear> gears;
  std::vector<IdealPlanetary> planetaries;
  std::vector<LossyGear> lossies;
  std::vector<Friction> frictions;
  std::vector<Motion> motions;
  std::vector<std::shared_ptr<const detail::ForceBase>> forces;
  std::vector<std::pair<Flange, Flange>> connections;
  mutable std::shared_ptr<const detail::Assembly> assembled;

  Part record(std::string name, ComponentKind kind, std::size_t index, std::initializer_list<std::pair<int, std::string>> ports) {
    for (const Record& r : records)
      if (r.name == name) phm::detail::raise<invalid_argument>("phm::dynamics::rotational::Model: duplicate component name '", name, "'");
    Record r{std::move(name), kind, index, {}, {}};
    Part part;
    part.index = records.size();
    for (const auto& [slot, pname] : ports) {
      r.has_port[static_cast<std::size_t>(slot)] = true;
      r.port_name[static_cast<std::size_t>(slot)] = pname;
      Flange f{part.index, slot};
      (slot == 0 ? part.a : slot == 1 ? part.b : part.support) = f;
    }
    records.push_back(std::move(r));
    assembled.reset();
    return part;
  }
};

Model::Model() : impl_(std::make_unique<Impl>()) {}
Model::~Model() = default;
Model::Model(const Model& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Model& Model::operator=(const Model& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

Part Model::add(Inertia inertia) {
  impl_->inertias.push_back(inertia);
  return impl_->record(inertia.name, ComponentKind::inertia, impl_->inertias.size() - 1, {{0, "flange_a"}, {1, "flange_b"}});
}
Part Model::add(Fixed fixed) {
  impl_->fixeds.push_back(fixed);
  return impl_->record(fixed.name, ComponentKind::fixed, impl_->fixeds.size() - 1, {{0, "flange"}});
}
Part Model::add(IdealGear gear) {
  impl_->gears.push_back(gear);
  return impl_->record(gear.name, ComponentKind::gear, impl_->gears.size() - 1, {{0, "flange_a"}, {1, "flange_b"}, {2, "support"}});
}
Part Model::add(LossyGear gear) {
  std::string name = gear.name;
  impl_->lossies.push_back(std::move(gear));
  return impl_->record(std::move(name), ComponentKind::lossy, impl_->lossies.size() - 1,
                       {{0, "flange_a"}, {1, "flange_b"}, {2, "support"}});
}
Part Model::add(IdealPlanetary planetary) {
  impl_->planetaries.push_back(planetary);
  return impl_->record(planetary.name, ComponentKind::planetary, impl_->planetaries.size() - 1,
                       {{0, "sun"}, {1, "ring"}, {2, "carrier"}});
}
Part Model::add(Friction friction) {
  const bool two_shafts = friction.kind == Friction::Kind::clutch || friction.kind == Friction::Kind::one_way_clutch;
  std::string name = friction.name;
  impl_->frictions.push_back(std::move(friction));
  if (two_shafts)
    return impl_->record(std::move(name), ComponentKind::friction, impl_->frictions.size() - 1, {{0, "flange_a"}, {1, "flange_b"}});
  return impl_->record(std::move(name), ComponentKind::friction, impl_->frictions.size() - 1,
                       {{0, "flange_a"}, {1, "flange_b"}, {2, "support"}});
}
Part Model::add(Motion motion) {
  std::string name = motion.name;
  impl_->motions.push_back(std::move(motion));
  return impl_->record(std::move(name), ComponentKind::motion, impl_->motions.size() - 1, {{0, "flange"}, {2, "support"}});
}
Part Model::add_force(std::shared_ptr<const detail::ForceBase> element) {
  std::initializer_list<std::pair<int, std::string>> none{};
  Part part = impl_->record(element->name(), ComponentKind::force, impl_->forces.size(), none);
  auto& r = impl_->records.back();
  for (const std::string_view pname : element->ports()) {
    int slot = -1;
    if (pname == "flange_a" || pname == "flange") slot = 0;
    else if (pname == "flange_b") slot = 1;
    else if (pname == "support") slot = 2;
    if (slot < 0 || r.has_port[static_cast<std::size_t>(slot)])
      phm::detail::raise<invalid_argument>(r.name, ": port name '", pname, "' must be one of flange_a/flange, flange_b, support (once each)");
    r.has_port[static_cast<std::size_t>(slot)] = true;
    r.port_name[static_cast<std::size_t>(slot)] = std::string(pname);
    (slot == 0 ? part.a : slot == 1 ? part.b : part.support) = Flange{part.index, slot};
  }
  impl_->forces.push_back(std::move(element));
  return part;
}

void Model::connect(Flange a, Flange b) {
  for (const Flange f : {a, b}) {
    if (f.component >= impl_->records.size() || f.port < 0 || f.port > 2 ||
        !impl_->records[f.component].has_port[static_cast<std::size_t>(f.port)])
      phm::detail::raise<invalid_argument>("phm::dynamics::rotational::Model::connect: no such flange (component ", f.component,
                                           ", port ", f.port, ")");
  }
  impl_->connections.emplace_back(a, b);
  impl_->assembled.reset();
}

std::size_t Model::size() const noexcept { return impl_->records.size(); }
const std::string& Model::name(std::size_t index) const { return impl_->records.at(index).name; }

// ---- Assembly ---------------------------------------------------------------------------

namespace {

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

constexpr std::size_t slot_id(std::size_t component, int slot) { return 3 * component + static_cast<std::size_t>(slot); }

/// Node structure: which port slots share an angle, which nodes are held, free indices.
struct Nodes {
  std::vector<int> free;            // per slot id: free node index, −1 grounded, −2 absent
  std::vector<double> ground_phi;   // per slot id (grounded only)
  std::size_t n = 0;
};

template <class Impl>
bool rigid_pair(const Impl& m, const typename Impl::Record& r) {
  if (r.kind == ComponentKind::inertia) return true;
  if (r.kind != ComponentKind::friction) return false;
  const auto k = m.frictions[r.index].kind;
  return k == Friction::Kind::bearing || k == Friction::Kind::brake;
}

template <class Impl>
Nodes build_nodes(const Impl& m) {
  const std::size_t slots = 3 * m.records.size();
  UnionFind uf(slots);
  for (std::size_t c = 0; c < m.records.size(); ++c)
    if (rigid_pair(m, m.records[c])) uf.unite(slot_id(c, 0), slot_id(c, 1));
  std::vector<bool> connected(slots, false);
  for (const auto& [a, b] : m.connections) {
    uf.unite(slot_id(a.component, a.port), slot_id(b.component, b.port));
    connected[slot_id(a.component, a.port)] = connected[slot_id(b.component, b.port)] = true;
  }
  std::map<std::size_t, std::vector<std::size_t>> sets;  // root -> slot ids
  for (std::size_t c = 0; c < m.records.size(); ++c)
    for (int s = 0; s < 3; ++s)
      if (m.records[c].has_port[static_cast<std::size_t>(s)]) sets[uf.find(slot_id(c, s))].push_back(slot_id(c, s));
  Nodes nodes;
  nodes.free.assign(slots, -2);
  nodes.ground_phi.assign(slots, 0.0);
  for (const auto& [root, members] : sets) {
    const auto& first = m.records[members.front() / 3];
    const std::string first_port = first.name + "." + first.port_name[members.front() % 3];
    bool grounded = false, any_connection = false;
    double phi = 0;
    std::string fixed_name;
    for (const std::size_t id : members) {
      const auto& r = m.records[id / 3];
      any_connection = any_connection || connected[id];
      if (r.kind != ComponentKind::fixed) continue;
      if (grounded)
        phm::detail::raise<invalid_argument>(fixed_name, " and ", r.name, ": two Fixed flanges on one node (over-determined)");
      grounded = true;
      fixed_name = r.name;
      phi = m.fixeds[r.index].phi0;
    }
    if (!any_connection && !grounded) {
      const std::size_t id = members.front();
      if (id % 3 == 2) grounded = true;  // an unconnected support is the housing (MSL useSupport = false)
      else if (first.kind != ComponentKind::inertia)
        phm::detail::raise<invalid_argument>(first_port, ": flange not connected");
    }
    const int index = grounded ? -1 : static_cast<int>(nodes.n++);
    for (const std::size_t id : members) {
      nodes.free[id] = index;
      nodes.ground_phi[id] = phi;
    }
  }
  return nodes;
}

void add_coef(detail::Row& row, int node, double coef) {
  if (node < 0) return;
  for (auto& [k, c] : row.coef)
    if (k == node) {
      c += coef;
      return;
    }
  row.coef.emplace_back(node, coef);
}

template <class Impl>
void add_rows(const Impl& m, const Nodes& nodes, detail::Assembly& a) {
  a.lossy_store.reserve(m.lossies.size());
  for (std::size_t c = 0; c < m.records.size(); ++c) {
    const auto& r = m.records[c];
    auto node = [&](int s) { return nodes.free[slot_id(c, s)]; };
    detail::KinematicRef k{c, {}, nullptr};
    if (r.kind == ComponentKind::gear) {
      detail::check_fields(m.gears[r.index]);
      const double ratio = m.gears[r.index].ratio;
      add_coef(k.row, node(0), 1.0);
      add_coef(k.row, node(1), -ratio);
      add_coef(k.row, node(2), ratio - 1.0);
    } else if (r.kind == ComponentKind::lossy) {
      const LossyGear& g = a.lossy_store.emplace_back(m.lossies[r.index]);
      g.validate();
      k.lossy = static_cast<int>(a.lossy.size());
      a.lossy.push_back({c, &g, a.kinematic.size(), node(0), node(1), node(2)});
      if (node(0) >= 0 && node(0) == node(2))
        phm::detail::raise<invalid_argument>(r.name, ": flange_a and support are on one node");
      add_coef(k.row, node(0), 1.0);
      add_coef(k.row, node(1), -g.ratio);
      add_coef(k.row, node(2), g.ratio - 1.0);
    } else if (r.kind == ComponentKind::planetary) {
      detail::check_fields(m.planetaries[r.index]);
      const double ratio = m.planetaries[r.index].ratio;
      add_coef(k.row, node(0), 1.0);
      add_coef(k.row, node(1), ratio);
      add_coef(k.row, node(2), -(1.0 + ratio));
    } else if (r.kind == ComponentKind::motion) {
      a.motion_store.push_back(m.motions[r.index]);
      if (!a.motion_store.back().w.value || !a.motion_store.back().a.value)
        phm::detail::raise<invalid_argument>(r.name, ": a motion source needs both w(t) and a(t)");
      add_coef(k.row, node(0), 1.0);
      add_coef(k.row, node(2), -1.0);
    } else {
      continue;
    }
    k.row.coef.erase(std::remove_if(k.row.coef.begin(), k.row.coef.end(), [](const auto& e) { return e.second == 0; }),
                     k.row.coef.end());
    if (k.row.coef.empty()) phm::detail::raise<invalid_argument>(r.name, ": all its flanges are fixed (over-determined)");
    a.kinematic.push_back(std::move(k));
  }
  std::size_t mi = 0;  // motion pointers after the store stops growing
  for (auto& k : a.kinematic)
    if (m.records[k.component].kind == ComponentKind::motion) k.motion = &a.motion_store[mi++];
}

template <class Impl>
void add_elements(const Impl& m, const Nodes& nodes, detail::Assembly& a) {
  a.friction_store.reserve(m.frictions.size());
  for (std::size_t c = 0; c < m.records.size(); ++c) {
    const auto& r = m.records[c];
    auto node = [&](int s) { return nodes.free[slot_id(c, s)]; };
    if (r.kind == ComponentKind::friction) {
      a.friction_store.push_back(m.frictions[r.index]);
      const Friction& f = a.friction_store.back();
      f.validate();
      const bool two = f.kind == Friction::Kind::clutch || f.kind == Friction::Kind::one_way_clutch;
      detail::FrictionRef ref{c, &f, two ? node(1) : node(0), two ? node(0) : node(2)};
      if (ref.p == ref.q) phm::detail::raise<invalid_argument>(r.name, ": both sides of the friction element are on one node");
      a.frictions.push_back(ref);
    } else if (r.kind == ComponentKind::force) {
      const auto& e = m.forces[r.index];
      e->validate();
      detail::ForceRef ref;
      ref.element = e.get();
      ref.component = c;
      const auto names = e->ports();
      ref.ports = names.size();
      for (std::size_t p = 0; p < names.size(); ++p) {
        const int slot = names[p] == "flange_b" ? 1 : (names[p] == "support" ? 2 : 0);
        ref.free[p] = node(slot);
        ref.ground[p] = nodes.ground_phi[slot_id(c, slot)];
      }
      ref.z_offset = a.z_count;
      ref.z_count = e->states();
      a.z_count += ref.z_count;
      a.z0.resize(a.z_count);
      e->initial_state(std::span<double>(a.z0).subspan(ref.z_offset, ref.z_count));
      a.forces.push_back(ref);
      a.keep_alive.push_back(e);
    }
  }
}

template <class Impl>
void set_inertias(const Impl& m, const Nodes& nodes, detail::Assembly& a) {
  a.J = Eigen::VectorXd::Zero(static_cast<Index>(a.n));
  a.phi0 = Eigen::VectorXd::Zero(static_cast<Index>(a.n));
  a.w0 = Eigen::VectorXd::Zero(static_cast<Index>(a.n));
  std::vector<bool> set(a.n, false);
  for (std::size_t c = 0; c < m.records.size(); ++c) {
    const auto& r = m.records[c];
    const int node = r.has_port[0] ? nodes.free[slot_id(c, 0)] : -1;
    a.output_node[c] = r.kind == ComponentKind::friction ? -3 : node;
    a.has_motion_output[c] = r.kind == ComponentKind::inertia;
    if (r.kind != ComponentKind::inertia) continue;
    const Inertia& in = m.inertias[r.index];
    detail::check_fields(in);
    if (node < 0) continue;  // an inertia held by a Fixed housing
    const auto k = static_cast<Index>(node);
    if (set[static_cast<std::size_t>(node)] && (a.phi0[k] != in.phi0 || a.w0[k] != in.w0))
      phm::detail::raise<invalid_argument>(r.name, ": initial values differ from those of a rigidly connected inertia");
    a.J[k] += in.J;
    a.phi0[k] = in.phi0;
    a.w0[k] = in.w0;
    set[static_cast<std::size_t>(node)] = true;
  }
}

void check_assembly(const detail::Assembly& a) {
  for (const auto& k : a.kinematic) {
    double residual = 0, scale = 0;
    for (const auto& [node, coef] : k.row.coef) {
      residual += coef * a.w0[node];
      scale += std::abs(coef * a.w0[node]);
    }
    if (k.motion != nullptr) residual -= k.motion->w(0.0);
    if (std::abs(residual) > 1e-12 * std::max(1.0, scale))
      phm::detail::raise<invalid_argument>(a.names[k.component], ": the initial speeds violate its constraint (residual ", residual, " rad/s)");
  }
  std::uint64_t rolling = 0;  // every LossyGear rolling forward with flange_a driving
  for (std::size_t j = 0; j < a.lossy.size(); ++j) rolling |= std::uint64_t{1} << (3 * j);
  if (a.n > 0 && !a.kkt_inverse(0, rolling))
    phm::detail::raise<invalid_argument>(
        "phm::dynamics::rotational::Model: singular model (a shaft without inertia that no constraint holds, or two Fixed "
        "flanges locked against each other through gears)");
}

}  // namespace

namespace detail {

std::optional<Eigen::MatrixXd> Assembly::kkt_inverse(std::uint64_t locked, std::uint64_t lossy_codes) const {
  const auto nn = static_cast<Index>(n);
  auto code = [&](std::size_t j) { return static_cast<LossyCode>((lossy_codes >> (3 * j)) & 7U); };
  Index stuck_lossy = 0;
  for (std::size_t j = 0; j < lossy.size(); ++j) stuck_lossy += code(j) == LossyCode::stuck ? 1 : 0;
  const auto m = static_cast<Index>(kinematic.size()) + std::popcount(locked) + stuck_lossy;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nn + m, nn + m);
  K.topLeftCorner(nn, nn).diagonal() = J;
  Index r = nn;
  auto put = [&](int node, double coef) {
    if (node < 0) return;
    K(r, node) += coef;
    K(node, r) += coef;
  };
  for (const auto& k : kinematic) {
    if (k.lossy < 0) {
      for (const auto& [node, coef] : k.row.coef) put(node, coef);
    } else {
      const LossyRef& g = lossy[static_cast<std::size_t>(k.lossy)];
      const LossyCode c = code(static_cast<std::size_t>(k.lossy));
      const double factor = c == LossyCode::stuck || g.gear->ideal()
                                ? 1.0
                                : g.gear->law(c == LossyCode::forward_a || c == LossyCode::forward_b,
                                              c == LossyCode::forward_a || c == LossyCode::backward_a).first;
      const double ratio = g.gear->ratio;
      // Row: the kinematic constraint; column: the torques the multiplier τ_a puts on the shafts.
      for (const auto& [node, row_coef, col_coef] :
           {std::tuple{g.a, 1.0, 1.0}, std::tuple{g.b, -ratio, -ratio * factor}, std::tuple{g.s, ratio - 1.0, ratio * factor - 1.0}}) {
        if (node < 0) continue;
        K(r, node) += row_coef;
        K(node, r) += col_coef;
      }
    }
    ++r;
  }
  for (std::size_t i = 0; i < frictions.size(); ++i) {
    if (!((locked >> i) & 1U)) continue;
    put(frictions[i].p, 1.0);
    put(frictions[i].q, -1.0);
    ++r;
  }
  for (std::size_t j = 0; j < lossy.size(); ++j) {
    if (code(j) != LossyCode::stuck) continue;
    put(lossy[j].a, 1.0);
    put(lossy[j].s, -1.0);
    ++r;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  lu.setThreshold(1e-13);
  if (!lu.isInvertible()) return std::nullopt;
  return Eigen::MatrixXd(lu.inverse());
}

}  // namespace detail

const detail::Assembly& Model::assembly() const {
  if (impl_->assembled) return *impl_->assembled;
  const Impl& m = *impl_;
  auto a = std::make_shared<detail::Assembly>();
  for (const auto& r : m.records) a->names.push_back(r.name);
  a->output_node.assign(m.records.size(), -1);
  a->has_motion_output.assign(m.records.size(), false);
  const Nodes nodes = build_nodes(m);
  a->n = nodes.n;
  set_inertias(m, nodes, *a);
  add_rows(m, nodes, *a);
  add_elements(m, nodes, *a);
  for (std::size_t i = 0; i < a->frictions.size(); ++i) {
    a->output_node[a->frictions[i].component] = a->frictions[i].p;
    a->has_motion_output[a->frictions[i].component] = true;
  }
  if (a->frictions.size() > 64) phm::detail::raise<invalid_argument>("phm::dynamics::rotational::Model: at most 64 friction elements");
  if (a->lossy.size() > 21) phm::detail::raise<invalid_argument>("phm::dynamics::rotational::Model: at most 21 LossyGear elements");
  check_assembly(*a);
  impl_->assembled = a;
  return *impl_->assembled;
}

void Model::validate() const { (void)assembly(); }

}  // namespace phm::dynamics::rotational
