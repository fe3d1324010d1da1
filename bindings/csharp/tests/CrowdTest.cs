// The C# binding's test, written as a Unity host would drive a crowd: a MonoBehaviour-like
// component (Start / Update every frame / OnDestroy) that owns the context and its buffers,
// allocates nothing per frame, re-reads a character's index buffer only when its mesh level
// changed and skins only re-posed characters. Main() plays the engine: it builds CesiumMan's
// type once and shares it with the shared scenario (docs/bindings.md; its hash must equal
// samples/host_c --checksum), mixed types and LoD cache files (saved, loaded back from a file
// and memory, characters bit-identical; corrupt files refused naming them); then the error
// paths and the struct layout against the library's. Exit code 0 when every check passed.
using System;
using System.Collections.Generic;
using System.IO;
using System.Runtime.InteropServices;
using Mlod;

// What Unity would provide; enough to keep the component's shape.
public class MonoBehaviour { }

public sealed class CrowdBehaviour : MonoBehaviour, IDisposable
{
    public CharacterType Kind; // the engine's loaded character type (a Unity asset would hold it); shared, not owned
    public int Characters = 100;
    public float DeltaTime = 1.0f / 64.0f;
    public Float3 CameraPosition = new Float3(0.0f, 1.5f, 0.0f);

    Context crowd;
    ulong[] ids;
    uint[] meshRecords;  // per character: the mesh its index buffer was written for
    uint[] indices;      // per frame buffers, sized once
    float[] positions;   // CPU-skinned vertices of the re-posed characters (GPU skinning would use the palette)
    public int IndexCount;

    public Context Crowd { get { return crowd; } }
    public ulong Id(int i) { return ids[i]; }

    public void Start()
    {
        crowd = new Context(new[] { Kind }, new ContextOptions { MaxCharacters = (uint)Characters, Metric = Native.LodDistance });
        ids = new ulong[Characters];
        meshRecords = new uint[Characters];
        for (int i = 0; i < Characters; ++i)
            ids[i] = crowd.Spawn(new Character { Position = new Float3(1.0f + 2.0f * i, 0.0f, 0.0f), Time = i / 64.0f });
        indices = new uint[crowd.Info.max_index_count];
        positions = new float[3 * crowd.Info.vertex_buffer_size];
    }

    public void Update()
    {
        crowd.BeginFrame(new Frame { Eye = CameraPosition, Dt = DeltaTime });
        crowd.UpdateAll();
        for (int i = 0; i < Characters; ++i)
        {
            var lod = crowd.GetLod(ids[i]);
            if (lod.mesh_records != meshRecords[i])
            {
                crowd.WriteIndices(ids[i], indices); // to the GPU, in an engine
                meshRecords[i] = lod.mesh_records;
            }
            if (lod.updated != 0 && i % 10 == 0)
                crowd.Skin(ids[i], positions, Span<float>.Empty); // a few, as a CPU-skinned LoD might
        }
    }

    /// <summary>One character's outputs into buffers the caller owns.</summary>
    public void ReadCharacter(int i, float[] skinned, uint[] characterIndices)
    {
        Array.Clear(skinned, 0, skinned.Length);
        IndexCount = crowd.WriteIndices(ids[i], characterIndices);
        crowd.Skin(ids[i], skinned, Span<float>.Empty);
    }

    public void OnDestroy() { Dispose(); }

    public void Dispose()
    {
        if (crowd != null) crowd.Dispose();
        crowd = null;
    }
}

public static class CrowdTest
{
    static int failures = 0;

    static void Check(bool ok, string what)
    {
        Console.WriteLine((ok ? "ok   " : "FAIL ") + what);
        if (!ok) ++failures;
    }

    static ulong Fnv1a(ulong hash, uint word)
    {
        for (int b = 0; b < 4; ++b)
        {
            hash ^= (word >> (8 * b)) & 0xFFu;
            hash *= 0x100000001b3UL;
        }
        return hash;
    }

    static MlodException Expect(Action action)
    {
        try { action(); }
        catch (MlodException e) { return e; }
        return null;
    }

    static void Scenario(CharacterType kind, string checksumFile)
    {
        string[] want = File.ReadAllText(checksumFile).Split(new[] { ' ', '\n' }, StringSplitOptions.RemoveEmptyEntries);
        var behaviour = new CrowdBehaviour { Kind = kind };
        behaviour.Start();
        behaviour.Update(); // first frame: the JIT compiles the frame path
        long before = GC.GetAllocatedBytesForCurrentThread();
        for (int frame = 1; frame < 60; ++frame) behaviour.Update();
        long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
        Check(allocated == 0, "59 frames (BeginFrame, Update, GetLod, WriteIndices, Skin) allocated " + allocated + " managed bytes");
        var info = behaviour.Crowd.Info;
        var skinned = new float[3 * info.vertex_buffer_size];
        var indices = new uint[info.max_index_count];
        behaviour.ReadCharacter(30, skinned, indices);
        ulong hash = 0xcbf29ce484222325UL;
        for (int i = 0; i < behaviour.IndexCount; ++i) hash = Fnv1a(hash, indices[i]);
        for (int i = 0; i < skinned.Length; ++i) hash = Fnv1a(hash, (uint)BitConverter.ToInt32(BitConverter.GetBytes(skinned[i]), 0));
        Check(behaviour.IndexCount.ToString() == want[1], "scenario: index count " + behaviour.IndexCount + " == host_c's " + want[1]);
        Check(info.vertex_buffer_size.ToString() == want[2], "scenario: vertex count == host_c's");
        Check(hash.ToString("x16") == want[0], "scenario: hash " + hash.ToString("x16") + " == host_c's " + want[0]);

        // Output spans are checked before the call; a stale id is the library's error.
        var crowd = behaviour.Crowd;
        bool refused = false;
        try { crowd.Skin(behaviour.Id(0), new float[30], Span<float>.Empty); }
        catch (ArgumentException e) { refused = e.Message.Contains("positions: 30 elements"); }
        Check(refused, "a too-small positions span is refused with ArgumentException");
        var small = Expect(() => crowd.WriteIndices(behaviour.Id(0), new uint[3]));
        Check(small != null && small.Code == Result.InvalidArgument, "a too-small index span is the library's InvalidArgument");
        ulong id = behaviour.Id(5);
        crowd.Despawn(id);
        var stale = Expect(() => crowd.GetLod(id));
        Check(stale != null && stale.Code == Result.InvalidHandle && stale.LibraryMessage.Contains("stale"),
              "a stale id throws InvalidHandle with the library's message" + (stale != null ? ": " + stale.LibraryMessage : ""));
        behaviour.OnDestroy();
    }

    // Two types in one crowd; the deprecated one-call context gives the same outputs.
    static void Types(Asset asset, CharacterType fine, string cesium)
    {
        using (var coarse = new CharacterType(asset, new uint[] { 2, 2, 2 }))
        using (var crowd = new Context(new[] { fine, coarse }, new ContextOptions { MaxCharacters = 4, Metric = Native.LodDistance }))
        using (var single = new Context(asset, new ContextOptions { MaxCharacters = 4, Metric = Native.LodDistance }))
        {
            var far = new Float3(200, 0, 0);
            ulong a = crowd.Spawn(new Character { Position = far });
            ulong b = crowd.Spawn(new Character { Position = far, Type = 1 });
            ulong c = single.Spawn(new Character { Position = far });
            foreach (var ctx in new[] { crowd, single })
            {
                ctx.BeginFrame(new Frame { Dt = 0.1f });
                ctx.UpdateAll();
            }
            var la = crowd.GetLod(a);
            var lb = crowd.GetLod(b);
            var info = crowd.Info;
            unsafe { Check(info.type_count == 2 && info.level_count[1] >= 4 && la.level[1] == info.level_count[1] - 1 && lb.level[1] == 1, "types: each character at its type's coarsest level"); }
            var ia = new uint[crowd.Info.max_index_count];
            var ic = new uint[single.Info.max_index_count];
            int na = crowd.WriteIndices(a, ia), nc = single.WriteIndices(c, ic);
            bool same = na == nc;
            for (int i = 0; same && i < na; ++i) same = ia[i] == ic[i];
            Check(same, "types: a type's character draws what the one-call context's does");
            using (var fresh = new Context(new[] { fine }, new ContextOptions { MaxCharacters = 1 }))
            {
                fresh.Spawn(new Character());
                var order = Expect(() => fresh.UpdateAll());
                Check(order != null && order.Code == Result.CallOrder, "Update before the first BeginFrame throws CallOrder");
                var full = Expect(() => fresh.Spawn(new Character()));
                Check(full != null && full.Code == Result.LimitExceeded, "a full pool throws LimitExceeded");
            }
            Check(fine.GetLevelError(1, 0, 0).max_error_m == 0 && fine.GetLevelError(1, 0, 3).max_error_m > 0,
                  "types: measured level errors, 0 at full detail");
            // Baked palettes (the types' default): reported by the type and its motion levels, and
            // at 40 m the default controller poses CesiumMan from them; a type without them has none.
            var motion = fine.GetLevelError(2, 0, 0);
            Check(fine.Info.baked_palette_bytes > 0 && motion.baked_bytes > 0 && motion.baked_max_error_m >= motion.baked_rms_error_m,
                  "types: baked palettes reported");
            using (var plain = new CharacterType(asset, new uint[] { 2, 2, 2 }, bakedPalettes: false))
            {
                Check(plain.Info.baked_palette_bytes == 0 && plain.GetLevelError(2, 0, 0).baked_bytes == 0,
                      "types: bakedPalettes false bakes none");
                foreach (var kind in new[] { fine, plain })
                    using (var at40 = new Context(new[] { kind }, new ContextOptions { MaxCharacters = 1 }))
                    {
                        ulong id = at40.Spawn(new Character { Position = new Float3(40, 0, 0) });
                        at40.BeginFrame(new Frame { Dt = 0.1f });
                        at40.UpdateAll();
                        Check(at40.GetLod(id).baked == (kind == fine ? 1u : 0u), "types: posed from baked palettes only when the type has them");
                    }
            }
            // The view reaches the library (screen-error metric, the default): a non-unit forward
            // is refused, a unit one taken.
            using (var viewed = new Context(new[] { fine }, new ContextOptions { MaxCharacters = 1 }))
            {
                viewed.Spawn(new Character { Position = new Float3(0, 0, -20) });
                var badView = Expect(() => viewed.BeginFrame(new Frame { Dt = 0.1f, Forward = new Float3(0, 0, -2), ViewportWidth = 1920 }));
                Check(badView != null && badView.Code == Result.InvalidArgument, "a non-unit forward throws InvalidArgument");
                viewed.BeginFrame(new Frame { Dt = 0.1f, Forward = new Float3(0, 0, -1), ViewportWidth = 1920 });
                viewed.UpdateAll();
            }
            var bad = Expect(() => crowd.Spawn(new Character { Type = 2 }));
            Check(bad != null && bad.Code == Result.InvalidArgument, "types: an unknown type index throws InvalidArgument");
            Cache(fine, cesium); // the type built here: one build fewer
        }
    }

    // Skinned positions, index buffer and palette of a near (full detail) and a far (reduced)
    // character of `kind` in a crowd of its own, after a few frames (one context per type:
    // the same slots, so the same update schedule).
    static List<float[]> CacheOutputs(CharacterType kind)
    {
        var outputs = new List<float[]>();
        using (var crowd = new Context(new[] { kind }, new ContextOptions { MaxCharacters = 2, Metric = Native.LodDistance }))
        {
            var ids = new[] { crowd.Spawn(new Character { Position = new Float3(3.0f, 0, 0), Time = 0.25f }),
                              crowd.Spawn(new Character { Position = new Float3(60.0f, 0, 0), Time = 0.25f }) };
            for (int frame = 0; frame < 4; ++frame)
            {
                crowd.BeginFrame(new Frame { Eye = new Float3(0.0f, 1.5f, 0.0f), Dt = 1.0f / 30.0f });
                crowd.UpdateAll();
            }
            var info = crowd.Info;
            foreach (ulong id in ids)
            {
                var positions = new float[3 * info.vertex_buffer_size];
                crowd.Skin(id, positions, Span<float>.Empty);
                var indices = new uint[info.max_index_count];
                int n = crowd.WriteIndices(id, indices);
                var palette = new float[16 * info.joint_count];
                crowd.GetPalette(id, palette);
                var all = new float[positions.Length + n + palette.Length]; // indices as their bit patterns
                Array.Copy(positions, all, positions.Length);
                for (int i = 0; i < n; ++i) all[positions.Length + i] = BitConverter.ToSingle(BitConverter.GetBytes(indices[i]), 0);
                Array.Copy(palette, 0, all, positions.Length + n, palette.Length);
                outputs.Add(all);
            }
        }
        return outputs;
    }

    static bool SameBits(float[] a, float[] b)
    {
        if (a.Length != b.Length) return false;
        for (int i = 0; i < a.Length; ++i)
            if (BitConverter.ToInt32(BitConverter.GetBytes(a[i]), 0) != BitConverter.ToInt32(BitConverter.GetBytes(b[i]), 0)) return false;
        return true;
    }

    static bool SameBytes(byte[] a, byte[] b)
    {
        if (a.Length != b.Length) return false;
        for (int i = 0; i < a.Length; ++i) if (a[i] != b[i]) return false;
        return true;
    }

    // LoD cache files: a saved type loads back bit for bit (file and memory) and drives
    // characters exactly as the built one; bad files throw the library's message naming them.
    static void Cache(CharacterType built, string cesium)
    {
        byte[] bytes = built.ToBytes();
        Check(bytes.Length == built.CacheSize && System.Text.Encoding.ASCII.GetString(bytes, 0, 8) == "MLODTYPE",
              "cache: ToBytes writes CacheSize bytes of an MLODTYPE file");
        string dir = Path.Combine(Path.GetTempPath(), "mlod-csharp-cache-" + System.Diagnostics.Process.GetCurrentProcess().Id);
        Directory.CreateDirectory(dir);
        try
        {
            string path = Path.Combine(dir, "cesium.mlod");
            using (var fromMemory = CharacterType.FromBytes(bytes))
            {
                fromMemory.Save(path);
                Check(SameBytes(File.ReadAllBytes(path), bytes), "cache: a type loaded from memory saves the same file");
                using (var fromFile = CharacterType.Load(path))
                {
                    Check(SameBytes(fromFile.ToBytes(), bytes) && fromFile.Info.vertex_buffer_size == built.Info.vertex_buffer_size,
                          "cache: a type loaded from the file gives the same bytes and info");
                    var want = CacheOutputs(built);
                    var m = CacheOutputs(fromMemory);
                    var f = CacheOutputs(fromFile);
                    Check(SameBits(m[0], want[0]) && SameBits(m[1], want[1]) && SameBits(f[0], want[0]) && SameBits(f[1], want[1]),
                          "cache: characters of the loaded types skin, index and pose bit for bit as the built type's");
                    Check(!SameBits(want[0], want[1]), "cache: the near and far characters differ (the comparison can fail)");
                }
            }
            var exact = new byte[bytes.Length];
            Check(built.SaveTo(exact) == bytes.Length && SameBytes(exact, bytes), "cache: SaveTo writes the bytes into a caller span");
            var shortSpan = new byte[bytes.Length - 1];
            bool refused = false;
            try { built.SaveTo(shortSpan); }
            catch (ArgumentException e) { refused = e.Message.Contains("need at least " + bytes.Length); }
            Check(refused && Array.TrueForAll(shortSpan, b => b == 0), "cache: a short span is refused with ArgumentException, nothing written");

            var flipped = (byte[])bytes.Clone();
            flipped[flipped.Length / 2] ^= 0x40;
            var version = (byte[])bytes.Clone();
            version[8] ^= 0x09; // the format version follows the 8-byte magic
            var truncated = new byte[bytes.Length / 3];
            Array.Copy(bytes, truncated, truncated.Length);
            var cases = new[] {
                Tuple.Create("truncated.mlod", truncated, Result.InvalidFormat),
                Tuple.Create("flipped.mlod", flipped, Result.InvalidFormat),
                Tuple.Create("version.mlod", version, Result.VersionMismatch),
            };
            foreach (var c in cases)
            {
                string file = Path.Combine(dir, c.Item1);
                File.WriteAllBytes(file, c.Item2);
                var e = Expect(() => CharacterType.Load(file).Dispose());
                Check(e != null && e.Code == c.Item3 && e.Call == "mlod_character_type_load" && e.LibraryMessage.Contains(c.Item1),
                      "cache: " + c.Item1 + " throws " + c.Item3 + " naming the file" + (e != null ? ": " + e.LibraryMessage : ""));
                var m = Expect(() => CharacterType.FromBytes(c.Item2).Dispose());
                Check(m != null && m.Code == c.Item3 && m.LibraryMessage.Contains("memory"),
                      "cache: the same bytes from memory throw " + c.Item3 + (m != null ? ": " + m.LibraryMessage : ""));
            }
            var glb = Expect(() => CharacterType.Load(cesium).Dispose());
            Check(glb != null && glb.Code == Result.InvalidFormat && glb.LibraryMessage.Contains("CesiumMan.glb"),
                  "cache: a glTF is not a cache file" + (glb != null ? ": " + glb.LibraryMessage : ""));
            var missing = Expect(() => CharacterType.Load(Path.Combine(dir, "no-such-file.mlod")).Dispose());
            Check(missing != null && missing.Code == Result.FileNotFound && missing.LibraryMessage.Contains("no-such-file.mlod"),
                  "cache: a missing file throws FileNotFound naming it");
            var empty = Expect(() => CharacterType.FromBytes(new byte[0]).Dispose());
            Check(empty != null && empty.Code == Result.InvalidFormat, "cache: no bytes throw InvalidFormat");
            var unwritable = Expect(() => built.Save(Path.Combine(Path.Combine(dir, "no-such-dir"), "x.mlod")));
            Check(unwritable != null && unwritable.Code == Result.Io && unwritable.LibraryMessage.Contains("no-such-dir"),
                  "cache: an unwritable path throws Io naming it" + (unwritable != null ? ": " + unwritable.LibraryMessage : ""));
        }
        finally
        {
            Directory.Delete(dir, true);
        }
    }

    static void ErrorPaths(string cesium)
    {
        string missing = Path.Combine(Path.GetDirectoryName(cesium), "no-such-file.glb");
        var e = Expect(() => new Asset(missing));
        Check(e != null && e.Code == Result.FileNotFound && e.LibraryMessage.Contains("no-such-file.glb"),
              "a missing file throws FileNotFound naming it" + (e != null ? ": " + e.LibraryMessage : ""));
        string dir = Path.Combine(Path.GetTempPath(), "mlod-csharp-" + System.Diagnostics.Process.GetCurrentProcess().Id);
        Directory.CreateDirectory(dir);
        string truncated = Path.Combine(dir, "truncated.glb");
        byte[] bytes = File.ReadAllBytes(cesium);
        Array.Resize(ref bytes, 4096);
        File.WriteAllBytes(truncated, bytes);
        e = Expect(() => new Asset(truncated));
        Directory.Delete(dir, true);
        Check(e != null && (e.Code == Result.InvalidFormat || e.Code == Result.Io) && e.LibraryMessage.Contains("truncated.glb"),
              "a truncated file throws InvalidFormat naming it" + (e != null ? ": " + e.LibraryMessage : ""));
    }

    // Every struct Mlod.Native declares has the library's layout: its fields (C names, C order)
    // at the library's offsets, a prefix when mlod.h appended fields since, and the same size
    // when every field is declared.
    static void Layout(string layoutFile)
    {
        var sizes = new Dictionary<string, int>();
        var offsets = new Dictionary<string, List<KeyValuePair<string, int>>>();
        foreach (string line in File.ReadAllLines(layoutFile))
        {
            string[] p = line.Split(' ');
            if (p[0] == "size") sizes[p[1]] = int.Parse(p[2]);
            else
            {
                if (!offsets.ContainsKey(p[1])) offsets[p[1]] = new List<KeyValuePair<string, int>>();
                offsets[p[1]].Add(new KeyValuePair<string, int>(p[2], int.Parse(p[3])));
            }
        }
        int checkedStructs = 0;
        foreach (Type t in Native.Structs)
        {
            if (!sizes.ContainsKey(t.Name)) { Check(false, "layout: the library has no struct " + t.Name); continue; }
            var fields = t.GetFields(System.Reflection.BindingFlags.Instance | System.Reflection.BindingFlags.Public);
            var declared = new List<KeyValuePair<string, int>>();
            foreach (var f in fields) declared.Add(new KeyValuePair<string, int>(f.Name, (int)Marshal.OffsetOf(t, f.Name)));
            declared.Sort((a, b) => a.Value.CompareTo(b.Value));
            var library = offsets[t.Name];
            bool ok = declared.Count <= library.Count;
            for (int i = 0; ok && i < declared.Count; ++i)
                ok = declared[i].Key == library[i].Key && declared[i].Value == library[i].Value;
            int size = Marshal.SizeOf(t);
            ok = ok && (declared.Count == library.Count ? size == sizes[t.Name] : size <= sizes[t.Name]);
            if (!ok) Check(false, "layout of " + t.Name + " (size " + size + ", library " + sizes[t.Name] + ")");
            else ++checkedStructs;
        }
        Check(checkedStructs == Native.Structs.Length && checkedStructs >= 20,
              "layout: " + checkedStructs + " structs match the library's sizes and offsets");
    }

    public static int Main(string[] args)
    {
        string assets = Environment.GetEnvironmentVariable("MLOD_ASSETS");
        string cesium = Path.Combine(Path.Combine(assets, "cesium-man"), "CesiumMan.glb");
        Layout(Environment.GetEnvironmentVariable("MLOD_ABI_LAYOUT"));
        // The asset and its default type, loaded and built once (the expensive step) as an
        // engine would at level load; every part of the test shares them.
        using (var asset = new Asset(cesium))
        using (var kind = new CharacterType(asset))
        {
            Scenario(kind, Environment.GetEnvironmentVariable("MLOD_SCENARIO_CHECKSUM"));
            Types(asset, kind, cesium);
        }
        ErrorPaths(cesium);
        Console.WriteLine(failures == 0 ? "all checks passed" : failures + " checks failed");
        return failures == 0 ? 0 : 1;
    }
}
