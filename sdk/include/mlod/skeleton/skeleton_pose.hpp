// Pose evaluation on the kept joints of a ReducedSkeleton, the full-size skinning palette
// it drives (GPU path: weights unchanged; removed joints at their held pose) and the
// influence merge (CPU path: a vertex's influences on joints whose palette entries are one
// matrix are merged; the others keep their own). Per frame: no allocation.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/reduced_skeleton.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"

namespace mlod {

// Samples `clip` at `time` for the kept joints only, with exactly core sampleClip's
// arithmetic (same results, bit for bit). out_locals has joint_count entries, indexed by
// original joint; entries of removed joints are left untouched.
void sampleKeptJoints(const Clip& clip, const ReducedSkeleton& reduced, float time, bool loop,
                      Transform* out_locals) noexcept;

// Model matrices of the kept joints: out_model[k] for kept[k] (kept_count entries).
// locals is indexed by original joint; only kept joints' entries are read.
void reducedLocalToModel(const SkeletalGraph& graph, const ReducedSkeleton& reduced, const Transform* locals,
                         Mat4* out_model) noexcept;

// Palette for ALL original joints: kept[k] gets model[k] * inverse_bind, a removed joint R
// model[A] * removed_bind[R] at its held pose (its kept ancestor A's entry, bitwise, where
// the two are one matrix), so the original weights skin unchanged.
void reducedSkinningPalette(const Skeleton& skeleton, const ReducedSkeleton& reduced, const Mat4* model,
                            Mat4* out_palette) noexcept;

// The entries of that palette which skinning through remapInfluences' merged influences can
// read (mlod's CPU path): every kept joint's and every removed joint's that keeps its own
// influence (merge[r] == r, its held-pose matrix). A merged joint's entry (merge[r] != r: a
// copy of its ancestor's) is left untouched, so this is the kept joints' palette under the
// paper's bind freeze, where every removed joint merges. Each entry written equals
// reducedSkinningPalette's bit for bit (it is that function's first part). Not for the
// original weights (GPU skinning): those read every entry.
void reducedMergedPalette(const Skeleton& skeleton, const ReducedSkeleton& reduced, const Mat4* model,
                          Mat4* out_palette) noexcept;

// Remaps one vertex's kMaxInfluences slots (sorted, zero-padded) through reduced.merge,
// merges slots that land on one joint (so skinning with the palette above is unchanged), and writes them back sorted by weight (ties:
// lower joint first), zero-padded. Weights still sum to what they summed to. Returns the
// number of non-zero slots. In and out may alias.
uint32_t remapInfluences(const ReducedSkeleton& reduced, const uint16_t* joints, const float* weights,
                         uint16_t* out_joints, float* out_weights) noexcept;

// remapInfluences over every vertex; out arrays have vertexCount() * kMaxInfluences entries.
// Returns the largest influence count of a vertex after merging.
uint32_t remapMeshInfluences(const SkinnedMesh& mesh, const ReducedSkeleton& reduced, uint16_t* out_joints,
                             float* out_weights) noexcept;

}  // namespace mlod
