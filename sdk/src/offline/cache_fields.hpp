// THE ONE PLACE THE CACHE FILE'S FIELDS ARE LISTED. Every struct a CharacterType holds has one
// fields() below, walked by the writer, the reader, the layout fingerprint and the size bound
// (cache_archive.hpp). Adding a member to one of these structs = adding one line `a(x.member);`
// here (and its check to cache_validate.cpp when it is an index or a count), then bumping
// kTypeCacheFormatVersion (type_cache.hpp) and docs/cache_format.md. Forgetting the bump is
// caught anyway: the layout fingerprint changes, so older files are refused, not misread.
// Members are walked in declaration order; a struct of plain words with no padding may be
// declared a blob (MLOD_CACHE_BLOB) and is then copied whole.
#pragma once
#include "mlod/offline/character_type.hpp"
#include "offline/cache_archive.hpp"

namespace mlod {

MLOD_CACHE_BLOB(Vec2, 4, 8);
MLOD_CACHE_BLOB(Vec3, 4, 12);
MLOD_CACHE_BLOB(Quat, 4, 16);
MLOD_CACHE_BLOB(Mat4, 4, 64);
MLOD_CACHE_BLOB(Transform, 4, 40);
MLOD_CACHE_BLOB(LevelError, 4, 8);
MLOD_CACHE_BLOB(MaterialRange, 4, 12);
MLOD_CACHE_BLOB(CollapseRecord, 4, 40);
MLOD_CACHE_BLOB(RecordBounds, 4, 32);
MLOD_CACHE_BLOB(BakedClip, 4, 24);

struct CacheAccess {
    // ---- core
    template <class A>
    static void fields(A& a, Skeleton& s) {
        a(s.names);
        a(s.parents);
        a(s.bind_local);
        a(s.inverse_bind);
        a(s.rotation_range);
    }
    template <class A>
    static void fields(A& a, SkinnedMesh& m) {
        a(m.positions);
        a(m.normals);
        a(m.uv0);
        a(m.joints);
        a(m.weights);
        a(m.indices);
        a(m.materials);
        a(m.max_influences);
    }
    // ---- skeleton layer
    template <class A>
    static void fields(A& a, SkeletonStats& s) {
        a(s.depth);
        a(s.children);
        a(s.neighbors);
        a(s.avg_neighbors);
        a(s.avg_depth);
        a(s.max_depth);
    }
    template <class A>
    static void fields(A& a, SubChain& c) {
        a(c.top);
        a(c.bottom);
        a(c.member_count);
    }
    template <class A>
    static void fields(A& a, SkeletalGraph& g) {
        a(g.stats_);
        a(g.labels_);
        a(g.parents_);
        a(g.inverse_bind_);
        a(g.chain_top_);
        a(g.chains_);
    }
    template <class A>
    static void fields(A& a, DropOrder& d) {
        a(d.max_minor_energy_);
        a(d.normalized_);
        a(d.order_);
        a(d.rank_);
        a(d.level_removed_);
        a(d.level_threshold_);
    }
    template <class A>
    static void fields(A& a, JointEnergies& e) {
        a(e.joint_count);
        a(e.clip_count);
        a(e.per_clip);
        a(e.max_over_clips);
    }
    template <class A>
    static void fields(A& a, SkeletonLodOptions& o) {
        a(o.hold);
        a(o.order);
    }
    template <class A>
    static void fields(A& a, SkeletonLod& s) {
        a(s.options_);
        a(s.energies_);
        a(s.graph_);
        a(s.orders_);
        a(s.costs_);
        a(s.held_trs_);
        a(s.held_matrix_);
        a(s.held_similar_);
        a(s.held_varies_);
        a(s.errors_);
        a(s.error_first_);
    }
    template <class A>
    static void fields(A& a, ReducedSkeleton& r) {
        a(r.joint_count);
        a(r.kept_count);
        a(r.level);
        a(r.kept);
        a(r.kept_parent);
        a(r.kept_fold);
        a(r.removed);
        a(r.remap);
        a(r.compact);
        a(r.merge);
        a(r.fold_matrix);
        a(r.fold_trs);
        a(r.fold_similar);
        a(r.removed_bind);
    }
    // ---- motion layer
    template <class A>
    static void fields(A& a, MotionTreeOptions& o) {
        a(o.cost);
        a(o.point_distance);
    }
    template <class A>
    static void fields(A& a, MotionTree& t) {
        a(t.key_count);
        a(t.joint_count);
        a(t.removal_order);
        a(t.removal_cost);
        a(t.removed_at);
    }
    template <class A>
    static void fields(A& a, MotionKeys& k) {
        a(k.joint_count);
        a(k.level);
        a(k.first_key_time);
        a(k.sample_rate);
        a(k.duration);
        a(k.positions);
        a(k.keys);
    }
    template <class A>
    static void fields(A& a, ClipMotionLod& c) {
        a(c.tree);
        a(c.levels);
    }
    // ---- mesh layer
    template <class A>
    static void fields(A& a, MeshLodOptions& o) {
        a(o.step);
        a(o.cost);
        a(o.eligibility);
        a(o.tau);
        a(o.max_influences);
        a(o.max_normal_change_degrees);
        a(o.max_valence);
        a(o.lock_seams);
        a(o.pose_samples);
        a(o.max_records);
        a(o.min_triangles);
        a(o.aggressive);
    }
    template <class A>
    static void fields(A& a, MeshLodStats& s) {
        a(s.welded_vertices);
        a(s.eligible_vertices);
        a(s.locked_by_rule);
        a(s.locked_by_topology);
        a(s.refused_topology);
        a(s.refused_valence);
        a(s.refused_seam);
        a(s.refused_normal);
        a(s.refused_area);
        a(s.boundary_edges);
        a(s.non_manifold_edges);
        a(s.removed_components);
    }
    template <class A>
    static void fields(A& a, MeshLod& m) {
        a(m.vertices);
        a(m.welded_of_vertex);
        a(m.triangles);
        a(m.triangle_material);
        a(m.materials);
        a(m.records);
        a(m.removed_triangles);
        a(m.dependencies);
        a(m.bounds);
        a(m.triangles_at_level);
        a(m.node_successor);
        a(m.node_merge_record);
        a(m.pose_palettes);
        a(m.pose_count);
        a(m.pose_joint_count);
        // vertex_triangle_first, vertex_triangles, record_vertex_first, record_vertices: derived
        // (indexMeshLodTopology), recomputed by the loader from the checked fields, not stored.
        a(m.source_vertex_count);
        a(m.source_triangle_count);
        a(m.safe_record_count);
        a(m.options);
        a(m.stats);
    }
    template <class A>
    static void fields(A& a, SharedMeshLevels& s) {
        a(s.indices);
        a(s.level_first);
        a(s.record_level);
        a(s.ranges);
        a(s.materials_per_level);
        a(s.errors);
    }
    // ---- CPU skinning
    template <class A>
    static void fields(A& a, SkinningSpan& s) {
        a(s.influences);
        a(s.vertex_count);
        a(s.first_vertex);
        a(s.first_output);
        a(s.indexed);
        a(s.index_offset);
        a(s.joint_offset);
        a(s.weight_offset);
    }
    template <class A>
    static void fields(A& a, SkinningStream& s) {
        a(s.vertex_count_);
        a(s.influence_limit_);
        a(s.joint_count_);
        a(s.has_normals_);
        a(s.spans_);
        a(s.attributes_);
        a(s.joints_);
        a(s.weights_);
        a(s.output_indices_);
        a(s.grouped_to_original_);
        a(s.compact_);
        a(s.decode_box_);
        a(s.compact_attributes_);
        a(s.compact_weights_);
    }
    // ---- the character type
    template <class A>
    static void fields(A& a, ClipInfo& c) {
        a(c.name);
        a(c.duration);
        a(c.sample_rate);
        a(c.first_key_time);
        a(c.key_count);
    }
    template <class A>
    static void fields(A& a, CharacterTypeOptions& o) {
        a(o.skeleton_levels);
        a(o.motion_levels);
        a(o.mesh_levels);
        a(o.influence_limit);
        a(o.compact_streams);
        a(o.baked_bytes_limit);
        a(o.skeleton_hold);
        a(o.motion_tree);
        a(o.mesh);
    }
    template <class A>
    static void fields(A& a, CharacterType& t) {
        a(t.source_);
        a(t.options_);
        a(t.unit_metres_);
        a(t.skeleton_data_);
        a(t.clips_);
        a(t.skeleton_);
        a(t.reduced_);
        a(t.window_reduced_);
        a(t.motion_);
        a(t.motion_map_);
        a(t.mesh_);
        a(t.shared_);
        a(t.streams_);
        a(t.stream_merge_);
        a(t.vertex_streams_);
        a(t.level_count_);
        a(t.errors_);
        a(t.max_errors_);
        a(t.vertex_speed_);
        a(t.bounding_radius_);
        a(t.drift_prefix_);
        a(t.velocity_change_prefix_);
        a(t.costs_);
        a(t.baked_clips_);
        a(t.baked_rows_);
    }

    // Checks of the loaded type (cache_validate.cpp); private members need this access.
    static Result validate(const CharacterType& type, const InputLimits& limits, const char* context, const Logger& log);
    // Every ReducedSkeleton the type holds gets its local-to-model slot schedule (derived from
    // the checked kept, kept_parent and kept_fold; not stored): a type array of reduced
    // skeletons added later must be planned here too, or reducedLocalToModel reads an empty
    // kept_group.
    static void planSchedules(CharacterType& type) {
        for (Array<ReducedSkeleton>* levels : {&type.reduced_, &type.window_reduced_})
            for (ReducedSkeleton& r : *levels) {
                r.resizeGroups();
                r.planGroups();
            }
    }
    // After validate(): the derived arrays are recomputed, the type named and marked built.
    static void markLoaded(CharacterType& type, const char* name) {
        indexMeshLodTopology(type.mesh_);
        type.buildCompactIndices();
        planSchedules(type);
        type.name_ = name;
        type.built_ = true;
    }
};

template <class A, class T>
void cacheVisit(A& a, T& x) {
    CacheAccess::fields(a, x);
}

}  // namespace mlod
