// C# binding of mlod over its C ABI (mlod.h): DllImport declarations (Mlod.Native, structs
// laid out as in C, field names as in C so the layout test can compare them by name with
// the library's), SafeHandle-owned objects, MlodException with the result code and the
// library's message, and Span/array outputs checked for size before any call.
// Compiles with Mono's mcs (-unsafe) and any newer C# compiler; no allocation per frame.
using System;
using System.Runtime.InteropServices;
using Microsoft.Win32.SafeHandles;

namespace Mlod
{
    public enum Result
    {
        Ok = 0,
        InvalidArgument = -1,
        InvalidHandle = -2,
        OutOfMemory = -3,
        VersionMismatch = -4,
        FileNotFound = -5,
        Io = -6,
        InvalidFormat = -7,
        InvalidData = -8,
        Unsupported = -9,
        NotFound = -10,
        LimitExceeded = -11,
        CallOrder = -12,
        Internal = -100,
    }

    /// <summary>A failed mlod call: the result code, the C function, the library's message.</summary>
    public sealed class MlodException : Exception
    {
        public Result Code { get; private set; }
        public string Call { get; private set; }
        public string LibraryMessage { get; private set; }

        public MlodException(Result code, string call, string message)
            : base(call + " failed (" + code + "): " + message)
        {
            Code = code;
            Call = call;
            LibraryMessage = message;
        }
    }

    public static unsafe class Native
    {
        public const string Library = "mlod"; // libmlod.so.0 through the dllmap in <program>.exe.config
        public const uint VersionMajor = 0, VersionMinor = 1, VersionPatch = 0;
        public const uint HeaderVersion = (VersionMajor << 22) | (VersionMinor << 12) | VersionPatch;
        public const int LayerCount = 3;
        public const uint LodDefault = 0, LodScreenSize = 1, LodScreenError = 2, LodDistance = 3; // MLOD_LOD_*
        public const uint SampleNlerp = 0x4, SkinUnitNormals = 0x8, HoldExtrapolated = 0x10, UnbakedPoses = 0x20; // mlod_context_desc.flags
        public const uint TypeCompactSkinning = 0x1, TypeNoBakedPalettes = 0x2; // mlod_character_type_desc.flags
        public const uint SkeletonHoldClipMean = 0, SkeletonHoldBind = 1, SkeletonHoldFit = 2, SkeletonHoldCurve = 3; // mlod_skeleton_lod_desc.hold
        public const uint SkeletonOrderMeasured = 0, SkeletonOrderEnergy = 1; // mlod_skeleton_lod_desc.order

        [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
        public delegate void LogFn(int level, IntPtr message, IntPtr userData);

        // ---- Structs: one per mlod.h struct, fields in C order; an appended field is one line.
        [StructLayout(LayoutKind.Sequential)] public struct mlod_allocator { public IntPtr alloc; public IntPtr free; public IntPtr user_data; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_logger { public IntPtr log; public IntPtr user_data; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_limits {
            public uint struct_size; public uint max_joints; public uint max_chain_depth; public uint max_vertices;
            public uint max_triangles; public uint max_clip_keys; public float max_clip_seconds; public float max_sample_rate;
            public ulong max_file_bytes; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_asset_load_desc {
            public uint struct_size; public IntPtr path; public float resample_rate; public mlod_allocator allocator;
            public mlod_logger logger; public float bvh_unit_metres; public IntPtr limits; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_material_range { public uint first_triangle; public uint triangle_count; public int material; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_clip_data {
            public IntPtr name; public uint key_count; public float sample_rate; public float first_key_time;
            public float duration; public IntPtr keys; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_asset_create_desc {
            public uint struct_size; public uint joint_count; public IntPtr joint_names; public IntPtr joint_parents;
            public IntPtr bind_pose; public IntPtr inverse_bind_matrices; public uint vertex_count;
            public uint influences_per_vertex; public IntPtr positions; public IntPtr normals; public IntPtr uv0;
            public IntPtr joints; public IntPtr weights; public IntPtr indices; public uint index_count;
            public uint material_range_count; public IntPtr material_ranges; public IntPtr clips; public uint clip_count;
            public mlod_allocator allocator; public mlod_logger logger; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_asset_info {
            public uint struct_size; public uint joint_count; public uint vertex_count; public uint triangle_count;
            public uint clip_count; public uint max_influences; public uint material_range_count;
            public uint source_vertex_count; public uint source_triangle_count; public uint rigid_attachment_count;
            public uint flags; public float unit_metres; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_clip_info {
            public uint struct_size; public uint key_count; public IntPtr name; public float duration;
            public float sample_rate; public float first_key_time; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_skeleton_lod_desc {
            public uint struct_size; public mlod_allocator allocator; public mlod_logger logger; public uint hold; public uint order; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_motion_lod_desc {
            public uint struct_size; public uint clip_index; public uint cost; public float point_distance;
            public uint materialized_levels; public mlod_allocator allocator; public mlod_logger logger; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_motion_level_info { public uint struct_size; public uint key_count; public uint tree_level; public float max_error_m; public float rms_error_m; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_level_error {
            public uint struct_size; public float max_error_m; public float rms_error_m; public float baked_max_error_m;
            public float baked_rms_error_m; public uint baked_bytes; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_lod_desc {
            public uint struct_size; public uint cost; public uint eligibility; public float tau; public uint max_influences;
            public float max_normal_change_degrees; public uint max_valence; public uint flags; public uint pose_samples;
            public uint max_records; public mlod_allocator allocator; public mlod_logger logger;
            public uint shared_level_count; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_lod_info {
            public uint struct_size; public uint vertex_count; public uint source_vertex_count;
            public uint source_triangle_count; public uint record_count; public uint min_triangle_count; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_record_info {
            public uint struct_size; public uint removed_triangle_count; public uint added_triangle_count;
            public uint vertex_first; public uint vertex_count; public uint parent_count; public uint child_count; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_state_level {
            public uint struct_size; public uint level; public uint applied_count; public uint progressive;
            public uint triangle_count; public uint vertex_count; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_view { public uint struct_size; public uint flags; public fixed float eye[3]; public fixed float planes[24]; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_mesh_shared_level { public uint struct_size; public uint triangle_count; public uint record_level; public float max_error_m; public float rms_error_m; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_character_type_desc {
            public uint struct_size; public fixed uint level_count[LayerCount]; public IntPtr mesh;
            public mlod_allocator allocator; public mlod_logger logger; public uint flags; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_character_type_info {
            public uint struct_size; public uint joint_count; public uint clip_count; public uint vertex_buffer_size;
            public uint max_index_count; public fixed uint level_count[LayerCount]; public uint flags;
            public uint baked_palette_bytes; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_character_type_load_desc {
            public uint struct_size; public IntPtr path; public IntPtr data; public UIntPtr size;
            public mlod_allocator allocator; public mlod_logger logger; public IntPtr limits; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_context_desc {
            public uint struct_size; public uint max_characters; public uint mesh_mode; public uint metric;
            public fixed float range_near[LayerCount]; public fixed float range_far[LayerCount];
            public fixed uint level_count[LayerCount]; public float hysteresis; public uint full_detail_layers;
            public uint flags; public uint isa; public uint max_update_interval; public IntPtr mesh;
            public mlod_allocator allocator; public mlod_logger logger; public float pixel_tolerance; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_context_info {
            public uint struct_size; public uint max_characters; public uint live_characters; public uint joint_count;
            public uint vertex_buffer_size; public uint max_index_count; public uint scratch_size;
            public fixed uint level_count[LayerCount]; public uint state_bytes_per_character;
            public uint palette_bytes_per_character; public uint isa; public uint type_count; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_character_desc {
            public uint struct_size; public uint clip; public float time; public float speed; public fixed float position[3];
            public float yaw; public float radius; public float lod_bias; public uint flags; public uint type; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_frame_desc {
            public uint struct_size; public fixed float eye[3]; public float dt; public float vertical_fov;
            public float viewport_height; public uint budget; public fixed uint reserved[2]; public ulong budget_limit;
            public fixed float forward[3]; public float viewport_width; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_character_lod {
            public uint struct_size; public fixed uint level[LayerCount]; public fixed float alpha[LayerCount];
            public uint kept_joints; public uint triangles; public uint vertices; public uint motion_keys;
            public uint mesh_records; public uint update_interval; public uint updated; public float error_px;
            public uint baked; }
        [StructLayout(LayoutKind.Sequential)] public struct mlod_frame_stats {
            public uint struct_size; public uint characters; public uint updated; public uint reserved; public ulong joints;
            public ulong full_joints; public ulong triangles; public ulong full_triangles; public ulong vertices;
            public ulong full_vertices; public uint budget_feasible; public uint budget_demoted;
            public float max_error_px; public float mean_error_px; }

        /// <summary>Every struct above, for the layout test.</summary>
        public static readonly Type[] Structs = {
            typeof(mlod_allocator), typeof(mlod_logger), typeof(mlod_limits), typeof(mlod_asset_load_desc), typeof(mlod_material_range),
            typeof(mlod_clip_data), typeof(mlod_asset_create_desc), typeof(mlod_asset_info), typeof(mlod_clip_info),
            typeof(mlod_skeleton_lod_desc), typeof(mlod_motion_lod_desc), typeof(mlod_motion_level_info), typeof(mlod_level_error),
            typeof(mlod_mesh_lod_desc), typeof(mlod_mesh_lod_info), typeof(mlod_mesh_record_info),
            typeof(mlod_mesh_state_level), typeof(mlod_mesh_view), typeof(mlod_mesh_shared_level),
            typeof(mlod_character_type_desc), typeof(mlod_character_type_info), typeof(mlod_character_type_load_desc),
            typeof(mlod_context_desc), typeof(mlod_context_info), typeof(mlod_character_desc),
            typeof(mlod_frame_desc), typeof(mlod_character_lod), typeof(mlod_frame_stats),
        };

        /// <summary>MLOD_INIT: a zeroed T with struct_size set (T starts with uint struct_size).</summary>
        public static T Init<T>() where T : struct
        {
            T value = default(T);
            object boxed = value;
            typeof(T).GetField("struct_size").SetValue(boxed, (uint)Marshal.SizeOf(typeof(T)));
            return (T)boxed;
        }

        // ---- Functions (the ones the safe layer uses; the rest of mlod.h is declared alike).
        const CallingConvention Cdecl = CallingConvention.Cdecl;
        [DllImport(Library, CallingConvention = Cdecl)] public static extern uint mlod_get_version();
        [DllImport(Library, CallingConvention = Cdecl)] public static extern IntPtr mlod_result_string(int result);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_asset_load(ref mlod_asset_load_desc desc, uint headerVersion, out IntPtr asset);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_asset_destroy(IntPtr asset);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_asset_get_info(AssetHandle asset, ref mlod_asset_info info);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_create(AssetHandle asset, ref mlod_character_type_desc desc, uint headerVersion, out IntPtr type);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_destroy(IntPtr type);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_get_info(CharacterTypeHandle type, ref mlod_character_type_info info);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_get_level_error(CharacterTypeHandle type, uint layer, uint clip, uint level, ref mlod_level_error error);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_load(ref mlod_character_type_load_desc desc, uint headerVersion, out IntPtr type);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_save(CharacterTypeHandle type, IntPtr utf8Path);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_type_save_to_memory(CharacterTypeHandle type, void* data, UIntPtr capacity, out UIntPtr size);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_create_for_types(IntPtr[] types, uint typeCount, ref mlod_context_desc desc, uint headerVersion, out IntPtr context);
        /// <summary>Deprecated in mlod.h: mlod_character_type_create, then mlod_context_create_for_types.</summary>
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_create(AssetHandle asset, ref mlod_context_desc desc, uint headerVersion, out IntPtr context);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_destroy(IntPtr context);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_get_info(ContextHandle context, ref mlod_context_info info);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_create(ContextHandle context, ref mlod_character_desc desc, out ulong id);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_destroy(ContextHandle context, ulong id);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_get(ContextHandle context, ulong id, ref mlod_character_desc desc);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_set(ContextHandle context, ulong id, ref mlod_character_desc desc);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_begin_frame(ContextHandle context, ref mlod_frame_desc desc);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_update_range(ContextHandle context, uint first, uint count, byte* scratch, uint scratchSize);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_get_lod(ContextHandle context, ulong id, ref mlod_character_lod lod);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_get_palette(ContextHandle context, ulong id, float* matrices, uint jointCapacity);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_write_indices(ContextHandle context, ulong id, uint indexSize, void* indices, uint capacity, out uint count);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_character_skin(ContextHandle context, ulong id, byte* scratch, uint scratchSize, float* positions, uint positionStride, float* normals, uint normalStride, uint vertexCapacity);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_get_stats(ContextHandle context, ref mlod_frame_stats stats);
        [DllImport(Library, CallingConvention = Cdecl)] public static extern int mlod_context_get_level_histogram(ContextHandle context, uint layer, uint* counts, uint capacity);
    }

    /// <summary>Calls into the library; the log hook keeps each thread's last error message.</summary>
    internal static class Calls
    {
        [ThreadStatic] static string lastMessage;
        static readonly Native.LogFn logFn = OnLog; // alive for the process: the library keeps the pointer
        static readonly IntPtr logPtr = Marshal.GetFunctionPointerForDelegate(logFn);

        static void OnLog(int level, IntPtr message, IntPtr userData)
        {
            if (level == 0 || (level == 1 && string.IsNullOrEmpty(lastMessage)))
                lastMessage = Marshal.PtrToStringAnsi(message);
        }

        internal static Native.mlod_logger Logger()
        {
            Native.mlod_logger logger;
            logger.log = logPtr;
            logger.user_data = IntPtr.Zero;
            return logger;
        }

        internal static void Begin() { lastMessage = null; }

        internal static void Check(int code, string call)
        {
            if (code == 0) return;
            string message = lastMessage;
            if (string.IsNullOrEmpty(message)) message = Marshal.PtrToStringAnsi(Native.mlod_result_string(code));
            lastMessage = null;
            throw new MlodException((Result)code, call, message);
        }

        /// <summary>A NUL-terminated UTF-8 copy of `s` (Marshal.FreeHGlobal it); a NUL inside is refused.</summary>
        internal static IntPtr Utf8(string s)
        {
            if (s == null) throw new ArgumentNullException("path");
            if (s.IndexOf('\0') >= 0) throw new ArgumentException("the path contains a NUL character", "path");
            byte[] bytes = System.Text.Encoding.UTF8.GetBytes(s);
            IntPtr p = Marshal.AllocHGlobal(bytes.Length + 1);
            Marshal.Copy(bytes, 0, p, bytes.Length);
            Marshal.WriteByte(p, bytes.Length, 0);
            return p;
        }

        internal static void Need(int have, long want, string what)
        {
            if (have < want)
                throw new ArgumentException(what + ": " + have + " elements, need at least " + want, what);
        }
    }

    public sealed class AssetHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        public AssetHandle() : base(true) { }
        internal void Set(IntPtr value) { SetHandle(value); }
        protected override bool ReleaseHandle() { return Native.mlod_asset_destroy(handle) == 0; }
    }

    public sealed class CharacterTypeHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        AssetHandle asset; // the asset outlives the type (DangerousAddRef until released)
        public CharacterTypeHandle() : base(true) { }
        internal void Set(IntPtr value, AssetHandle owner) { SetHandle(value); asset = owner; }
        protected override bool ReleaseHandle()
        {
            bool ok = Native.mlod_character_type_destroy(handle) == 0;
            if (asset != null) asset.DangerousRelease();
            return ok;
        }
    }

    public sealed class ContextHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        SafeHandle[] owners; // the asset or the types, each DangerousAddRef'd until the context is destroyed
        public ContextHandle() : base(true) { }
        internal void Set(IntPtr value, SafeHandle[] referenced) { SetHandle(value); owners = referenced; }
        protected override bool ReleaseHandle()
        {
            bool ok = Native.mlod_context_destroy(handle) == 0;
            if (owners != null) foreach (var owner in owners) owner.DangerousRelease();
            return ok;
        }
    }

    /// <summary>Every layer of an asset built once (the expensive step), or loaded from an LoD
    /// cache file (docs/cache_format.md); immutable, shared by any number of contexts on any threads.</summary>
    public sealed class CharacterType : IDisposable
    {
        internal readonly CharacterTypeHandle Handle;
        public readonly Native.mlod_character_type_info Info;

        /// <param name="levelCounts">levels per layer; null -> the default 4 each</param>
        /// <param name="compactSkinning">MLOD_TYPE_COMPACT_SKINNING: compact CPU skinning streams</param>
        /// <param name="bakedPalettes">false: MLOD_TYPE_NO_BAKED_PALETTES</param>
        public unsafe CharacterType(Asset asset, uint[] levelCounts = null, bool compactSkinning = false,
                                    bool bakedPalettes = true)
        {
            var desc = Native.Init<Native.mlod_character_type_desc>();
            for (int l = 0; levelCounts != null && l < Native.LayerCount; ++l) desc.level_count[l] = levelCounts[l];
            desc.flags = (compactSkinning ? Native.TypeCompactSkinning : 0u) | (bakedPalettes ? 0u : Native.TypeNoBakedPalettes);
            desc.logger = Calls.Logger();
            bool added = false;
            asset.Handle.DangerousAddRef(ref added);
            IntPtr raw;
            Calls.Begin();
            int code = Native.mlod_character_type_create(asset.Handle, ref desc, Native.HeaderVersion, out raw);
            if (code != 0) asset.Handle.DangerousRelease();
            Calls.Check(code, "mlod_character_type_create");
            Handle = new CharacterTypeHandle();
            Handle.Set(raw, asset.Handle);
            Info = ReadInfo(Handle);
        }

        CharacterType(CharacterTypeHandle loaded) { Handle = loaded; Info = ReadInfo(loaded); }

        static Native.mlod_character_type_info ReadInfo(CharacterTypeHandle handle)
        {
            var info = Native.Init<Native.mlod_character_type_info>();
            Calls.Begin();
            Calls.Check(Native.mlod_character_type_get_info(handle, ref info), "mlod_character_type_get_info");
            return info;
        }

        /// <summary>A type from an LoD cache file (`mlod cook`, Save); no asset behind it. A
        /// truncated, corrupt or other-version file throws MlodException naming it.</summary>
        public static CharacterType Load(string path)
        {
            IntPtr utf8 = Calls.Utf8(path);
            try
            {
                var desc = Native.Init<Native.mlod_character_type_load_desc>();
                desc.path = utf8;
                return Load(ref desc);
            }
            finally
            {
                Marshal.FreeHGlobal(utf8);
            }
        }

        /// <summary>A type from the bytes of a cache file (ToBytes); only read during the call.</summary>
        public static unsafe CharacterType FromBytes(ReadOnlySpan<byte> data)
        {
            byte none = 0; // an empty span has no address: point at a byte, size 0
            fixed (byte* p = &MemoryMarshal.GetReference(data))
            {
                var desc = Native.Init<Native.mlod_character_type_load_desc>();
                desc.data = (IntPtr)(data.IsEmpty ? &none : p);
                desc.size = (UIntPtr)data.Length;
                return Load(ref desc);
            }
        }

        static CharacterType Load(ref Native.mlod_character_type_load_desc desc)
        {
            desc.logger = Calls.Logger();
            IntPtr raw;
            Calls.Begin();
            Calls.Check(Native.mlod_character_type_load(ref desc, Native.HeaderVersion, out raw), "mlod_character_type_load");
            var handle = new CharacterTypeHandle();
            handle.Set(raw, null);
            try { return new CharacterType(handle); }
            catch { handle.Dispose(); throw; }
        }

        /// <summary>Write this type's cache file at `path` (replaced whole).</summary>
        public void Save(string path)
        {
            IntPtr utf8 = Calls.Utf8(path);
            try
            {
                Calls.Begin();
                Calls.Check(Native.mlod_character_type_save(Handle, utf8), "mlod_character_type_save");
            }
            finally
            {
                Marshal.FreeHGlobal(utf8);
            }
        }

        /// <summary>The bytes of this type's cache file (CacheSize of them).</summary>
        public unsafe long CacheSize
        {
            get
            {
                UIntPtr size;
                Calls.Begin();
                Calls.Check(Native.mlod_character_type_save_to_memory(Handle, null, UIntPtr.Zero, out size), "mlod_character_type_save_to_memory");
                return (long)size.ToUInt64();
            }
        }

        /// <summary>Write this type's cache file into `output` (at least CacheSize bytes;
        /// ArgumentException before anything is written otherwise); returns the bytes written.</summary>
        public unsafe int SaveTo(Span<byte> output)
        {
            Calls.Need(output.Length, CacheSize, "output");
            UIntPtr written;
            Calls.Begin();
            fixed (byte* p = &MemoryMarshal.GetReference(output))
                Calls.Check(Native.mlod_character_type_save_to_memory(Handle, p, (UIntPtr)output.Length, out written), "mlod_character_type_save_to_memory");
            return (int)written.ToUInt64();
        }

        /// <summary>This type's cache file as bytes; the same type gives the same bytes.</summary>
        public byte[] ToBytes()
        {
            var bytes = new byte[CacheSize];
            int written = SaveTo(bytes);
            if (written != bytes.Length) Array.Resize(ref bytes, written);
            return bytes;
        }

        /// <summary>The measured error of a level of a layer (MLOD_LAYER_*) for a clip.</summary>
        public Native.mlod_level_error GetLevelError(uint layer, uint clip, uint level)
        {
            var error = Native.Init<Native.mlod_level_error>();
            Calls.Begin();
            Calls.Check(Native.mlod_character_type_get_level_error(Handle, layer, clip, level, ref error), "mlod_character_type_get_level_error");
            return error;
        }

        /// <summary>Destroyed once every context over it is disposed too.</summary>
        public void Dispose() { Handle.Dispose(); }
    }

    public struct Float3
    {
        public float X, Y, Z;
        public Float3(float x, float y, float z) { X = x; Y = y; Z = z; }
    }

    /// <summary>A loaded character asset; immutable, usable from any thread.</summary>
    public sealed class Asset : IDisposable
    {
        internal readonly AssetHandle Handle;
        public Native.mlod_asset_info Info;

        public Asset(string path)
        {
            IntPtr utf8 = Calls.Utf8(path);
            try
            {
                var desc = Native.Init<Native.mlod_asset_load_desc>();
                desc.path = utf8;
                desc.logger = Calls.Logger();
                IntPtr raw;
                Calls.Begin();
                Calls.Check(Native.mlod_asset_load(ref desc, Native.HeaderVersion, out raw), "mlod_asset_load");
                Handle = new AssetHandle();
                Handle.Set(raw);
            }
            finally
            {
                Marshal.FreeHGlobal(utf8);
            }
            Info = Native.Init<Native.mlod_asset_info>();
            Calls.Begin();
            Calls.Check(Native.mlod_asset_get_info(Handle, ref Info), "mlod_asset_get_info");
        }

        /// <summary>Destroys the asset once every context made from it is disposed too.</summary>
        public void Dispose() { Handle.Dispose(); }
    }

    public class ContextOptions
    {
        public uint MaxCharacters, MeshMode, Metric, Flags, Isa, MaxUpdateInterval, FullDetailLayers;
        public float[] RangeNear, RangeFar; // per layer; null -> defaults
        public uint[] LevelCounts;          // per layer; null -> defaults
        public float Hysteresis;
        public float PixelTolerance; // the screen-error metric's bound, pixels; 0 -> default
    }

    public struct Character
    {
        public uint Clip, Flags;
        public uint Type; // index into the context's types (0 for a one-type context)
        public float Time, Speed, Yaw, Radius, LodBias;
        public Float3 Position;
    }

    public struct Frame
    {
        public Float3 Eye;
        public float Dt, VerticalFov, ViewportHeight;
        public uint Budget;
        public ulong BudgetLimit;
        /// <summary>The unit view direction and the viewport width in pixels, given together: the
        /// screen-error metric then bounds the pixel scale off the view axis too. Both 0: on-axis.</summary>
        public Float3 Forward;
        public float ViewportWidth;
    }

    /// <summary>A crowd of one asset's characters. Threading as mlod.h: BeginFrame on one
    /// thread; Update on disjoint ranges from several (each with its own scratch); reads from any.</summary>
    public sealed unsafe class Context : IDisposable
    {
        readonly ContextHandle handle;
        public readonly Native.mlod_context_info Info;
        readonly byte[] scratch; // this object's scratch: Update() and Skin() without one of their own

        /// <summary>A crowd over character types built once (cheap); characters name their type
        /// by index. ContextOptions.LevelCounts must be null: the types hold them.</summary>
        public Context(CharacterType[] types, ContextOptions options)
        {
            if (types == null || types.Length == 0) throw new ArgumentException("types: expected one or more", "types");
            var desc = Describe(options);
            var raws = new IntPtr[types.Length];
            var owners = new SafeHandle[types.Length];
            int added = 0;
            try
            {
                for (; added < types.Length; ++added)
                {
                    bool ok = false;
                    types[added].Handle.DangerousAddRef(ref ok);
                    owners[added] = types[added].Handle;
                    raws[added] = types[added].Handle.DangerousGetHandle();
                }
                IntPtr raw;
                Calls.Begin();
                Calls.Check(Native.mlod_context_create_for_types(raws, (uint)raws.Length, ref desc, Native.HeaderVersion, out raw),
                            "mlod_context_create_for_types");
                handle = new ContextHandle();
                handle.Set(raw, owners);
            }
            catch
            {
                for (int i = 0; i < added; ++i) owners[i].DangerousRelease();
                throw;
            }
            Info = Native.Init<Native.mlod_context_info>();
            Calls.Begin();
            Calls.Check(Native.mlod_context_get_info(handle, ref Info), "mlod_context_get_info");
            scratch = NewScratch();
        }

        /// <summary>A one-type context of an asset (deprecated in mlod.h: CharacterType, then
        /// Context(types, options)).</summary>
        public Context(Asset asset, ContextOptions options)
        {
            var desc = Describe(options);
            bool added = false;
            asset.Handle.DangerousAddRef(ref added);
            IntPtr raw;
            Calls.Begin();
            int code = Native.mlod_context_create(asset.Handle, ref desc, Native.HeaderVersion, out raw);
            if (code != 0) asset.Handle.DangerousRelease();
            Calls.Check(code, "mlod_context_create");
            handle = new ContextHandle();
            handle.Set(raw, new SafeHandle[] { asset.Handle });
            Info = Native.Init<Native.mlod_context_info>();
            Calls.Begin();
            Calls.Check(Native.mlod_context_get_info(handle, ref Info), "mlod_context_get_info");
            scratch = NewScratch();
        }

        static Native.mlod_context_desc Describe(ContextOptions options)
        {
            var desc = Native.Init<Native.mlod_context_desc>();
            desc.max_characters = options.MaxCharacters;
            desc.mesh_mode = options.MeshMode;
            desc.metric = options.Metric;
            for (int l = 0; l < Native.LayerCount; ++l)
            {
                if (options.RangeNear != null) desc.range_near[l] = options.RangeNear[l];
                if (options.RangeFar != null) desc.range_far[l] = options.RangeFar[l];
                if (options.LevelCounts != null) desc.level_count[l] = options.LevelCounts[l];
            }
            desc.hysteresis = options.Hysteresis;
            desc.full_detail_layers = options.FullDetailLayers;
            desc.flags = options.Flags;
            desc.isa = options.Isa;
            desc.max_update_interval = options.MaxUpdateInterval;
            desc.pixel_tolerance = options.PixelTolerance;
            desc.logger = Calls.Logger();
            return desc;
        }

        public byte[] NewScratch() { return new byte[Math.Max(1u, Info.scratch_size)]; }

        public ulong Spawn(Character c)
        {
            var desc = ToNative(c);
            ulong id;
            Calls.Begin();
            Calls.Check(Native.mlod_character_create(handle, ref desc, out id), "mlod_character_create");
            return id;
        }

        public void Despawn(ulong id)
        {
            Calls.Begin();
            Calls.Check(Native.mlod_character_destroy(handle, id), "mlod_character_destroy");
        }

        public void Move(ulong id, Float3 position)
        {
            Native.mlod_character_desc desc = default(Native.mlod_character_desc);
            desc.struct_size = (uint)sizeof(Native.mlod_character_desc); // no boxing: hosts move characters every frame
            Calls.Begin();
            Calls.Check(Native.mlod_character_get(handle, id, ref desc), "mlod_character_get");
            desc.position[0] = position.X; desc.position[1] = position.Y; desc.position[2] = position.Z;
            Calls.Check(Native.mlod_character_set(handle, id, ref desc), "mlod_character_set");
        }

        static Native.mlod_character_desc ToNative(Character c)
        {
            var d = Native.Init<Native.mlod_character_desc>();
            d.clip = c.Clip; d.time = c.Time; d.speed = c.Speed; d.yaw = c.Yaw; d.radius = c.Radius;
            d.lod_bias = c.LodBias; d.flags = c.Flags; d.type = c.Type;
            d.position[0] = c.Position.X; d.position[1] = c.Position.Y; d.position[2] = c.Position.Z;
            return d;
        }

        public void BeginFrame(Frame f)
        {
            Native.mlod_frame_desc d = default(Native.mlod_frame_desc);
            d.struct_size = (uint)sizeof(Native.mlod_frame_desc); // MLOD_INIT without boxing: no allocation per frame
            d.eye[0] = f.Eye.X; d.eye[1] = f.Eye.Y; d.eye[2] = f.Eye.Z;
            d.dt = f.Dt; d.vertical_fov = f.VerticalFov; d.viewport_height = f.ViewportHeight;
            d.budget = f.Budget; d.budget_limit = f.BudgetLimit;
            d.forward[0] = f.Forward.X; d.forward[1] = f.Forward.Y; d.forward[2] = f.Forward.Z;
            d.viewport_width = f.ViewportWidth;
            Calls.Begin();
            Calls.Check(Native.mlod_context_begin_frame(handle, ref d), "mlod_context_begin_frame");
        }

        /// <summary>Update slots [first, first + count); pass a scratch of NewScratch() per thread.</summary>
        public void Update(uint first, uint count, byte[] threadScratch = null)
        {
            byte[] s = threadScratch ?? scratch;
            Calls.Need(s.Length, Info.scratch_size, "scratch");
            Calls.Begin();
            fixed (byte* p = s)
                Calls.Check(Native.mlod_context_update_range(handle, first, count, p, (uint)s.Length), "mlod_context_update_range");
        }

        public void UpdateAll() { Update(0, Info.max_characters); }

        public Native.mlod_character_lod GetLod(ulong id)
        {
            Native.mlod_character_lod lod = default(Native.mlod_character_lod);
            lod.struct_size = (uint)sizeof(Native.mlod_character_lod);
            Calls.Begin();
            Calls.Check(Native.mlod_character_get_lod(handle, id, ref lod), "mlod_character_get_lod");
            return lod;
        }

        /// <summary>joint_count column-major 4x4 matrices into `matrices` (16 floats each).</summary>
        public void GetPalette(ulong id, Span<float> matrices)
        {
            Calls.Need(matrices.Length, 16L * Info.joint_count, "matrices");
            Calls.Begin();
            fixed (float* p = &MemoryMarshal.GetReference(matrices))
                Calls.Check(Native.mlod_character_get_palette(handle, id, p, Info.joint_count), "mlod_character_get_palette");
        }

        /// <summary>The current level's index buffer; returns the number of indices written.</summary>
        public int WriteIndices(ulong id, Span<uint> indices)
        {
            uint count;
            Calls.Begin();
            fixed (uint* p = &MemoryMarshal.GetReference(indices))
                Calls.Check(Native.mlod_character_write_indices(handle, id, 4, p, (uint)indices.Length, out count), "mlod_character_write_indices");
            return (int)count;
        }

        /// <summary>CPU Power-Skinned positions (and normals unless empty), 3 floats per vertex of
        /// the build's vertex buffer; each span holds at least 3 * vertex_buffer_size floats.</summary>
        public void Skin(ulong id, Span<float> positions, Span<float> normals, byte[] threadScratch = null)
        {
            byte[] s = threadScratch ?? scratch;
            long need = 3L * Info.vertex_buffer_size;
            Calls.Need(positions.Length, need, "positions");
            if (!normals.IsEmpty) Calls.Need(normals.Length, need, "normals");
            Calls.Need(s.Length, Info.scratch_size, "scratch");
            Calls.Begin();
            fixed (byte* ps = s)
            fixed (float* pp = &MemoryMarshal.GetReference(positions))
            fixed (float* pn = &MemoryMarshal.GetReference(normals))
                Calls.Check(Native.mlod_character_skin(handle, id, ps, (uint)s.Length, pp, 12, normals.IsEmpty ? null : pn, 12,
                                                       Info.vertex_buffer_size), "mlod_character_skin");
        }

        public Native.mlod_frame_stats GetStats()
        {
            Native.mlod_frame_stats stats = default(Native.mlod_frame_stats);
            stats.struct_size = (uint)sizeof(Native.mlod_frame_stats);
            Calls.Begin();
            Calls.Check(Native.mlod_context_get_stats(handle, ref stats), "mlod_context_get_stats");
            return stats;
        }

        public uint[] GetLevelHistogram(uint layer)
        {
            Native.mlod_context_info info = Info;
            uint levels = layer < Native.LayerCount ? info.level_count[layer] : 0;
            var counts = new uint[Math.Max(1u, levels)];
            Calls.Begin();
            fixed (uint* p = counts)
                Calls.Check(Native.mlod_context_get_level_histogram(handle, layer, p, levels), "mlod_context_get_level_histogram");
            Array.Resize(ref counts, (int)levels);
            return counts;
        }

        public void Dispose() { handle.Dispose(); }
    }
}
