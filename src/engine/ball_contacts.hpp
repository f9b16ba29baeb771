// Ball-ball contacts of one contact law: the persistent contact set (pairs, results,
// history), the break log of bonded laws, and every operation on them. A class template
// whose members are compiled once per law (src/engine/laws/*.cpp), so the engine itself
// never instantiates a kernel per law.
#pragma once

#include <vector>

#include "engine/backend.hpp"
#include "engine/contact_arrays.hpp"
#include "kernels/contact/linear.hpp"
#include "kernels/contact/wall_law.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/integrate.hpp"
#include "kernels/measure.hpp"
#include "kernels/timestep.hpp"

namespace dem {

// Touching (or bonded) ball-ball contact: ball indices, force and stored shear force on j.
struct ContactRecord {
  int i, j;
  std::array<double, 3> force, shear;
  double overlap;   // m
  int bond;         // BondState
  GlobalId gi, gj;  // global ids
  int pair;         // index in the current pair list
};

// The law-independent part of a contact set, handed to the next law when it changes.
struct ContactCarry {
  PairList pairs;
  ReverseIndex reverse;
  RealView overlap;
  BondHistory bonds;      // empty for laws without bonds
  BondStrength strength;  // the law's: the strengths of bonds that `bonds` holds none for
};

// The largest overlap / smaller radius of a contact set and its balls (-1: nothing touches).
struct PairOverlapPeak {
  double ratio = 0;
  int i = -1, j = -1;
};

template <class Law>
class BallContacts {
 public:
  BallContacts(const Law& law, Backend backend);

  Law& law() { return law_; }
  const Law& law() const { return law_; }
  const ContactSet<Law>& set() const { return set_; }
  // Bytes held: the contact set and the break log (one event per pair, bonded laws).
  std::size_t bytes() const { return set_.bytes() + log_.events.span() * sizeof(BreakEvent); }

  // Takes a new pair list for the balls `p`, carrying history over the pairs it shares with
  // the current one (matched by global ids); bonded pairs beyond the list's cut-off are kept in
  // it. With `keep_results` the last step's pair forces are carried too (a rebuild between
  // steps, Engine::reorder_balls), else they are released first and the next step computes
  // them. Returns how many bonded pairs were kept beyond the cut-off.
  int adopt(PairList pairs, ReverseIndex reverse, const ParticleViews& p, const BondMemory& memory,
            bool keep_results = false);
  // Starts from the contacts of another law: bond states are carried when both laws have
  // bonds, all other state starts fresh (a contact handed over with an overlap is loaded
  // by it in the first step).
  void adopt_from(const ContactCarry& from, const ParticleViews& p, const BondMemory& memory);
  ContactCarry carry() const;

  void compute_forces(const ParticleViews& p, const Box& box, double dt, double time);
  CriticalStep critical_timestep(const ParticleViews& p, const Box& box, const WallSet& walls,
                                 const WallLaws<WallLaw>& wall_laws, bool conservative,
                                 const WallReach& reach);
  PairSums sums();
  PairOverlapPeak overlap_peak(const ParticleViews& p) const;
  std::vector<ContactRecord> records(const ParticleViews& p) const;

  // Bonds every touching contact that has never been bonded; returns how many.
  int bond_touching(const ParticleViews& p, const Box& box);
  // Sets the bond state of the given pairs (indices into the current list); kBonded pairs
  // get strengths drawn from the law's BondStrength.
  void set_bond_state(const std::vector<int>& pairs, int state, const ParticleViews& p);
  // Breaks recorded since the last drain, sorted by (time, gi, gj).
  std::vector<BreakEvent> drain_breaks();

  // The whole contact set as host arrays, and back (a checkpoint of the same law's set for
  // the balls `p`, in the order it was saved in); the restored set is the saved one pair for
  // pair, history included.
  ContactArrays save() const;
  void restore(const ContactArrays& arrays, const ParticleViews& p);

 private:
  bool bonds_unbreakable() const;
  void size_log();

  Law law_;
  Backend backend_;
  ContactSet<Law> set_;
  BreakLog log_;
  bool log_unbreakable_ = false;   // the log was sized for bonds that cannot break
  bool log_new_contacts_ = false;  // ... for contacts that bond when they form
  // The set holds each bond's strengths: the law draws them per bond, or bonds adopted from
  // another law or a checkpoint have strengths other than this law's fixed ones.
  bool per_bond_strengths_ = false;
};

}  // namespace dem
