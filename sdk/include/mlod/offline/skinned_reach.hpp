// How far a character reaches from its model-space origin: the radius of a sphere about a
// character's position that holds it, in the asset's own units (a centimetre rig's is ~100).
// What a host's radius 0 stands for (CharacterType::boundingRadius, `mlod lod`'s default).
#pragma once

#include "mlod/core/model.hpp"
#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {

// The farthest skinned vertex from the origin over the poses the mesh build sampled (the bind
// pose and every clip's). 1 when there is no vertex or the distance is not finite.
float skinnedReach(const MeshLod& lod);

// The farthest joint from the origin over the bind pose and every key of every clip (a
// skeleton without a mesh, e.g. a BVH). 1 when there is no joint or it is 0 or not finite.
float jointReach(const Asset& asset);

}  // namespace mlod
