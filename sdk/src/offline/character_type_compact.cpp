// The compact form of a type's shared mesh levels: each level's index buffer over its own
// vertices numbered densely in ascending id order (the order its skinning streams write in
// grouped output), so a host can skin a coarse level into a buffer of just its vertices:
// dense writes instead of a few vertices scattered over the whole vertex buffer.
#include "mlod/offline/character_type.hpp"

namespace mlod {

void CharacterType::buildCompactIndices() {
    const uint32_t levels = options_.mesh_levels;
    size_t total = 0;
    for (uint32_t l = 0; l < levels; ++l) total += static_cast<size_t>(shared_.levelTriangleCount(l)) * 3;
    compact_indices_.clear();
    compact_indices_.reserve(total);
    compact_offset_.assign(levels, 0);
    Array<uint32_t> rank(compact_indices_.get_allocator().resource());
    rank.assign(mesh_.vertexCount(), 0);
    for (uint32_t l = 0; l < levels; ++l) {
        const SkinningStream& stream = streams_[l];  // merge 0: every merge has the level's vertex set
        const uint32_t* ids = stream.groupedToOriginal();
        for (uint32_t g = 0; g < stream.vertexCount(); ++g) rank[ids[g]] = g;
        compact_offset_[l] = compact_indices_.size();
        const uint32_t* idx = shared_.levelIndices(l);
        const size_t n = static_cast<size_t>(shared_.levelTriangleCount(l)) * 3;
        for (size_t i = 0; i < n; ++i) compact_indices_.push_back(rank[idx[i]]);  // every index is a level vertex
    }
}

bool CharacterType::sharedLevelsMatchStreams() const {
    Array<uint32_t> stamp(compact_indices_.get_allocator().resource());
    stamp.assign(mesh_.vertexCount(), 0);
    for (uint32_t l = 0; l < options_.mesh_levels && l < streams_.size(); ++l) {
        const SkinningStream& stream = streams_[l];
        const uint32_t* ids = stream.groupedToOriginal();
        for (uint32_t g = 0; g < stream.vertexCount(); ++g) stamp[ids[g]] = l + 1;
        const uint32_t* idx = shared_.levelIndices(l);
        const size_t n = static_cast<size_t>(shared_.levelTriangleCount(l)) * 3;
        for (size_t i = 0; i < n; ++i)
            if (stamp[idx[i]] != l + 1) return false;
    }
    return true;
}

}  // namespace mlod
