#pragma once
// The registry of contact pieces: the one place a piece is listed. The contact engine
// (dem/engine/contact_engine.cpp), its history, its per-pair constants, the stored
// energy and the checkpoint follow these lists (dem/engine/contact/piece_list.hpp).
//
// NormalLaws: the normal-law slot, exactly one of them per run, chosen by
//   `material.normal_law` (its `name`); the law also owns the contact time.
// OptionalPieces: each on when the engine effect it names (`effect`) is listed.
//
// A new piece: its header (the interface of dem/engine/contact/pair.hpp), one line here,
// and a test of it in tests/dem/test_contact_pieces.cpp.
#include "dem/engine/contact/cohesion.hpp"
#include "dem/engine/contact/hertz.hpp"
#include "dem/engine/contact/normal.hpp"
#include "dem/engine/contact/piece_list.hpp"
#include "dem/engine/contact/rolling.hpp"
#include "dem/engine/contact/tangential.hpp"
#include "dem/engine/contact/twisting.hpp"

namespace tidalfrag::dem::contact {

using NormalLaws = PieceList<NormalSpring, HertzSpring>;
using OptionalPieces = PieceList<TangentialSpring, RollingSpring, TwistingSpring, Cohesion>;

using Registry = PieceRegistry<NormalLaws, OptionalPieces>;

}  // namespace tidalfrag::dem::contact
