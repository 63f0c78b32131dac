"""Tests of the cagex Python module (lib/python) against the command line.

Run by ctest (python_module) with PYTHONPATH at the built package, CAGEX_CLI
the cagex executable and CAGEX_SOURCE_DIR the checkout: python3 -m pytest
tests/python (or python3 -m unittest discover tests/python).
"""
import inspect
import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import cagex

SOURCE = os.environ.get("CAGEX_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(SOURCE, "resources", "examples")
CLI = os.environ.get("CAGEX_CLI", "")
S0 = os.path.join(EXAMPLES, "quadruped-rest.obj")
S1 = os.path.join(EXAMPLES, "quadruped-gallop.obj")
T0 = os.path.join(EXAMPLES, "longneck-rest.obj")
REF = os.path.join(EXAMPLES, "longneck-gallop-reference.obj")
T0_QUAD = os.path.join(EXAMPLES, "longneck-quad-rest.obj")
REF_QUAD = os.path.join(EXAMPLES, "longneck-quad-gallop-reference.obj")


def need_cli(test):
    return unittest.skipUnless(CLI and os.access(CLI, os.X_OK), "CAGEX_CLI (the cagex executable) is not set")(test)


def cli(*args):
    """Runs cagex; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def same_bits(a, b):
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


class Temp(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="cagex_py_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)


@need_cli
class RunEqualsCommandLine(Temp):
    """cagex.run gives the command line's results to the last bit."""

    CASES = {
        # The defaults (joint cage, MVC, full fit with the linear regulariser,
        # detail optimisation, 3 geodesic frames), as README's example.
        "defaults": dict(cli=[], py={}, t0=T0, ref=REF),
        # Green coordinates on the quad target, box cage, another regulariser,
        # no detail optimisation, an ARAP path of 2 frames.
        "gc_quad_box": dict(
            cli=["--coords", "gc", "--cage", "box", "--regularizer", "affine", "--regularize", "0.3",
                 "--no-optimize", "--frames", "2", "--interp", "arap"],
            py=dict(coordinates_kind="gc", cage_kind="box", fit_regularizer="affine", fit_weight=0.3,
                    detail_enabled=False, interpolation_frames=2, interpolation_method="arap"),
            t0=T0_QUAD, ref=REF_QUAD),
    }

    def check_case(self, name):
        case = self.CASES[name]
        cli_out = os.path.join(self.tmp, "cli")
        code, _, err = cli("run", "--s0", S0, "--s1", S1, "--t0", case["t0"], "--reference", case["ref"],
                           "--out", cli_out, "--quiet", *case["cli"])
        self.assertEqual(code, 0, err)
        r = cagex.run(s0=S0, s1=S1, t0=case["t0"], reference=case["ref"], **case["py"])
        t = r.targets[0]
        # In memory against the files the command line wrote (17 digits: exact).
        self.assertTrue(same_bits(t.T1.V, cagex.read_mesh(os.path.join(cli_out, "T1.obj")).V))
        if t.optimized:
            self.assertTrue(same_bits(t.T_op.V, cagex.read_mesh(os.path.join(cli_out, "T_op.obj")).V))
        frames = sorted(f for f in os.listdir(cli_out) if f.startswith("frame_"))
        self.assertEqual(len(frames), len(t.frames))
        self.assertGreater(len(frames), 2)
        for f, x in zip(frames, t.frames):
            self.assertTrue(same_bits(x, cagex.read_mesh(os.path.join(cli_out, f)).V), f)
        self.assertTrue(same_bits(r.cage.V, cagex.read_mesh(os.path.join(cli_out, "cage.obj")).V))
        self.assertTrue(same_bits(r.deformed_cage_V, cagex.read_mesh(os.path.join(cli_out, "cage_deformed.obj")).V))
        # The files run(..).write() makes are the command line's, byte for byte.
        py_out = os.path.join(self.tmp, "py")
        names = r.write(py_out)
        self.assertEqual(sorted(names), sorted(os.listdir(cli_out)))
        self.assertIn("T_ref.obj", names)  # the refinement is on by default
        for n in names:
            if n == "metrics.json":
                continue  # its timings differ; compared below
            with open(os.path.join(cli_out, n), "rb") as a, open(os.path.join(py_out, n), "rb") as b:
                self.assertEqual(a.read(), b.read(), n)
        # metrics.json: the same numbers but for the timings, the run's date and
        # the output folder.
        import json
        with open(os.path.join(cli_out, "metrics.json")) as f:
            m_cli = json.load(f)
        m_py = r.metrics()

        def strip(x):
            if isinstance(x, dict):
                return {k: strip(v) for k, v in x.items() if "seconds" not in k}
            if isinstance(x, list):
                return [strip(v) for v in x]
            return x
        for m in (m_cli, m_py):
            del m["run"]["date"]
        self.assertEqual(m_cli["params"].pop("out"), cli_out)
        self.assertEqual(m_py["params"].pop("out"), py_out)
        self.assertEqual(strip(m_cli), strip(m_py))

    def test_defaults(self):
        self.check_case("defaults")

    def test_green_quad_box(self):
        self.check_case("gc_quad_box")

    def test_sequence(self):
        """s1 as a list is a whole source sequence, as `cagex run --s1 A B C`."""
        poses = [S1, S0, S1]
        cli_out, py_out = os.path.join(self.tmp, "cli"), os.path.join(self.tmp, "py")
        code, _, err = cli("run", "--s0", S0, "--s1", *poses, "--t0", T0, "--out", cli_out, "--quiet",
                           "--frames", "0", "--no-optimize")
        self.assertEqual(code, 0, err)
        r = cagex.run(s0=S0, s1=poses, t0=T0, out=py_out, interpolation_frames=0, detail_enabled=False)
        seq = r.sequence
        self.assertEqual(seq.frames, 3)
        self.assertEqual(len(seq.files), 3)
        self.assertEqual(len(seq.targets[0].frames), 3)
        self.assertEqual(len(seq.fit_residual_relative), 3)
        names = sorted(os.listdir(py_out))
        self.assertEqual(names, sorted(os.listdir(cli_out)))
        self.assertGreater(len(names), 8)
        for n in names:
            if n != "metrics.json":
                with open(os.path.join(cli_out, n), "rb") as a, open(os.path.join(py_out, n), "rb") as b:
                    self.assertEqual(a.read(), b.read(), n)
        # Frames 0 and 2 are the same pose: the same output, to the bit.
        self.assertTrue(same_bits(seq.targets[0].frames[0], seq.targets[0].frames[2]))
        # Meshes give what their files give.
        m = cagex.run(s0=cagex.read_mesh(S0), s1=[cagex.read_mesh(p) for p in poses], t0=cagex.read_mesh(T0),
                      interpolation_frames=0, detail_enabled=False)
        self.assertEqual(m.sequence.files, [])
        for a, b in zip(m.sequence.targets[0].frames, seq.targets[0].frames):
            self.assertTrue(same_bits(a, b))
        with self.assertRaises(cagex.Mismatch) as ctx:
            cagex.run(s0=S0, s1=[S1, T0], t0=T0)
        self.assertIn("frame 1 of S1", str(ctx.exception))

    def test_sequence_reference(self):
        """Per-frame answers give what `cagex run --sequence-reference` gives."""
        poses = [S1, S0]
        answers = [REF, T0]
        cli_out = os.path.join(self.tmp, "cli")
        code, _, err = cli("run", "--s0", S0, "--s1", *poses, "--t0", T0, "--sequence-reference", *answers,
                           "--out", cli_out, "--quiet", "--frames", "0")
        self.assertEqual(code, 0, err)
        with open(os.path.join(cli_out, "metrics.json")) as f:
            expected = json.load(f)["sequence"]["targets"][0]["reference"]
        for given in (answers, [cagex.read_mesh(p) for p in answers]):
            r = cagex.run(s0=S0, s1=poses, t0=T0, sequence_reference=given, interpolation_frames=0)
            errors = r.sequence.targets[0].reference_error
            self.assertEqual([e["rms"] for e in errors], expected["rms"])
            self.assertEqual([e["max"] for e in errors], expected["max"])
        with self.assertRaises(cagex.InvalidArgument) as ctx:
            cagex.run(s0=S0, s1=poses, t0=T0, sequence_reference=[T0])
        self.assertIn("sequence", str(ctx.exception))

    def test_meshes_as_inputs(self):
        """Mesh objects give what their files give."""
        a = cagex.run(s0=S0, s1=S1, t0=T0, interpolation_frames=1, detail_max_iterations=3)
        b = cagex.run(s0=cagex.read_mesh(S0), s1=cagex.read_mesh(S1), t0=[cagex.read_mesh(T0)],
                      interpolation_frames=1, detail_max_iterations=3)
        self.assertTrue(same_bits(a.targets[0].result.V, b.targets[0].result.V))
        self.assertEqual(len(b.targets[0].frames), 3)


@need_cli
class SameErrors(Temp):
    """A refused value gives the command line's message, origin the keyword."""

    CASES = [
        (["--omega", "nan"], dict(detail_omega=float("nan"))),
        (["--omega", "nan"], dict(detail_omega="nan")),
        (["--omega", "0"], dict(detail_omega=0)),
        (["--frames", "2.5"], dict(interpolation_frames=2.5)),
        (["--frames", "-1"], dict(interpolation_frames=-1)),
        (["--coords", "xyz"], dict(coordinates_kind="xyz")),
        (["--cage-vertices", "3"], dict(cage_vertices=3)),
        (["--regularizer", "tikhonow"], dict(fit_regularizer="tikhonow")),
        (["--optimize", "--fit-tolerance", "2"], dict(fit_tolerance=2.0)),
    ]

    def test_parameter_messages(self):
        for cli_args, py_args in self.CASES:
            with self.subTest(cli=cli_args):
                code, _, err = cli("run", "--s0", S0, "--s1", S1, "--t0", T0, "--out",
                                   os.path.join(self.tmp, "x"), *cli_args)
                self.assertEqual(code, 2, err)
                m = re.match(r"cagex: error: (--[a-z-]+): (.*)\n$", err)
                self.assertIsNotNone(m, err)
                with self.assertRaises(cagex.InvalidArgument) as ctx:
                    cagex.run(s0=S0, s1=S1, t0=T0, **py_args)
                self.assertIsInstance(ctx.exception, ValueError)
                name = next(iter(py_args))
                self.assertEqual(str(ctx.exception), name + ": " + m.group(2))

    def test_dotted_key_is_the_same_parameter(self):
        with self.assertRaises(cagex.InvalidArgument) as ctx:
            cagex.run(s0=S0, s1=S1, t0=T0, **{"detail.omega": -1.0})
        self.assertEqual(str(ctx.exception), "detail.omega: detail.omega: -1.0 is outside [1e-06, 1000000]")

    def test_unknown_keyword(self):
        with self.assertRaises(TypeError) as ctx:
            cagex.run(s0=S0, s1=S1, t0=T0, omega=0.2)
        self.assertIn("'omega'", str(ctx.exception))

    def test_file_messages(self):
        missing = os.path.join(self.tmp, "missing.obj")
        code, _, err = cli("run", "--s0", missing, "--s1", S1, "--t0", T0, "--out", os.path.join(self.tmp, "x"))
        self.assertEqual(code, 2)
        with self.assertRaises(cagex.FileNotFound) as ctx:
            cagex.run(s0=missing, s1=S1, t0=T0)
        self.assertIsInstance(ctx.exception, FileNotFoundError)
        self.assertEqual("cagex: error: " + str(ctx.exception) + "\n", err)
        # A broken file: the parser's message, naming the line.
        bad = os.path.join(self.tmp, "bad.obj")
        with open(bad, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
        code, _, err = cli("info", bad)
        with self.assertRaises(cagex.IndexOutOfRange) as ctx:
            cagex.read_mesh(bad)
        self.assertEqual("cagex: error: " + str(ctx.exception) + "\n", err)
        self.assertIn("line 4", str(ctx.exception))

    def test_mismatched_sources(self):
        code, _, err = cli("run", "--s0", S0, "--s1", T0, "--t0", T0, "--out", os.path.join(self.tmp, "x"))
        self.assertEqual(code, 2)
        with self.assertRaises(cagex.Mismatch) as ctx:
            cagex.run(s0=S0, s1=T0, t0=T0)
        self.assertEqual("cagex: error: " + str(ctx.exception) + "\n", err)


class Defaults(unittest.TestCase):
    def test_signature_defaults_are_the_table(self):
        sig = inspect.signature(cagex.run)
        table = cagex.parameter_table()
        self.assertGreater(len(table), 20)
        for p in table:
            self.assertEqual(sig.parameters[p["name"]].default, p["default"], p["key"])
            self.assertEqual(p["name"], p["key"].replace(".", "_"))
            self.assertIn(p["name"], cagex.run.__doc__)

    def test_known_defaults(self):
        d = cagex.defaults()
        self.assertEqual(d["cage_kind"], "joint")
        self.assertEqual(d["cage_vertices"], 40)
        self.assertEqual(d["coordinates_kind"], "mvc")
        self.assertIs(d["fit_local_cages"], True)
        self.assertEqual(d["fit_local_parts"], 6)
        self.assertEqual(d["fit_local_blend"], 0.03)
        self.assertEqual(d["fit_local_margin"], 1.0)
        self.assertEqual(d["fit_local_anchor"], 0.0)
        self.assertEqual(d["fit_regularizer"], "linear")
        self.assertEqual(d["fit_weight"], 0.1)
        self.assertIs(d["detail_enabled"], True)
        self.assertEqual(d["interpolation_frames"], 3)
        self.assertEqual(d["interpolation_method"], "geodesic")

    def test_run_uses_the_defaults(self):
        r = cagex.run(s0=S0, s1=S1, t0=T0, interpolation_frames=0, detail_enabled=False)
        used = r.parameters
        for name, value in cagex.defaults().items():
            if name not in ("interpolation_frames", "detail_enabled"):
                self.assertEqual(used[name], value, name)
        self.assertEqual(r.targets[0].frames, [])
        self.assertIsNone(r.targets[0].T_op)

    @need_cli
    def test_command_line_help_shows_the_same_defaults(self):
        code, out, _ = cli("run", "--help")
        self.assertEqual(code, 0)
        text = " ".join(out.split())
        for p in cagex.parameter_table():
            if not p["cli"]:
                continue
            d = p["default"]
            shown = d if isinstance(d, str) else ("true" if d is True else "false" if d is False else None)
            if shown is None:
                continue  # numbers: printed by JSON, checked through cli_help below
            self.assertIn("(default: " + shown, text, p["key"])
        for p in cagex.parameter_table():
            if p["cli"]:
                self.assertIn(" ".join(p["cli_help"].split()), text, p["key"])


@need_cli
class Version(unittest.TestCase):
    def test_version_names_the_commit(self):
        code, out, _ = cli("--version")
        self.assertEqual(code, 0)
        m = re.fullmatch(r"cagex (\S+) \(git ([0-9a-f]{12}(-dirty)?|unknown)\)\n", out)
        self.assertIsNotNone(m, out)
        self.assertEqual(m.group(1), cagex.__version__)
        inside = subprocess.run(["git", "-C", SOURCE, "rev-parse", "--git-dir"], capture_output=True)
        if inside.returncode == 0:
            # The commit built is this checkout's HEAD or, when commits were made
            # since the build, one of its ancestors (a fresh clone's build: HEAD).
            commit = m.group(2).split("-")[0]
            self.assertNotEqual(commit, "unknown", out)
            ancestor = subprocess.run(["git", "-C", SOURCE, "merge-base", "--is-ancestor", commit, "HEAD"])
            self.assertEqual(ancestor.returncode, 0, (out, "not HEAD or an ancestor of it"))


class Stages(unittest.TestCase):
    """The stage functions, one by one, give the run's numbers."""

    @classmethod
    def setUpClass(cls):
        # The paper's own stages (MVC, the global cage), which the stage
        # functions below reproduce one by one.
        cls.run_result = cagex.run(s0=S0, s1=S1, t0=T0, interpolation_frames=2, interpolation_method="linear",
                                   coordinates_kind="mvc", fit_local_cages=False)
        cls.t0 = cagex.read_mesh(T0)

    def test_mesh_views(self):
        m = cagex.read_mesh(T0)
        v = m.V
        self.assertEqual(v.shape, (m.num_vertices, 3))
        self.assertEqual(v.dtype, np.float64)
        self.assertFalse(v.flags.owndata)  # a view on the C++ positions
        v[0, 0] += 1.0
        self.assertEqual(m.V[0, 0], v[0, 0])
        self.assertEqual(m.face_starts.shape, (m.num_faces + 1,))
        self.assertFalse(m.face_vertices.flags.writeable)
        self.assertEqual(len(m.faces), m.num_faces)
        tri = cagex.Mesh(np.eye(3), [[0, 1, 2]])
        self.assertTrue(tri.is_triangle_mesh())
        quad = cagex.Mesh(np.zeros((4, 3)), face_vertices=[0, 1, 2, 3], face_sizes=[4])
        self.assertTrue(quad.is_quad_mesh())
        with self.assertRaises(cagex.IndexOutOfRange) as ctx:
            cagex.Mesh(np.eye(3), [[0, 1, 3]])
        self.assertEqual(str(ctx.exception), "Mesh: face 0 refers to vertex 3, but the mesh has 3 vertices")
        with self.assertRaises(cagex.Mismatch):
            tri.V = np.zeros((4, 3))

    def test_write_read_round_trip(self):
        with tempfile.TemporaryDirectory() as d:
            for ext in ("obj", "off", "ply", "om"):
                p = os.path.join(d, "t." + ext)
                cagex.write_mesh(p, self.t0)
                back = cagex.read_mesh(p)
                self.assertTrue(same_bits(back.V, self.t0.V), ext)
                self.assertTrue(back.same_faces(self.t0), ext)

    def test_validate(self):
        rep = cagex.validate(self.t0)
        self.assertEqual(rep["num_vertices"], self.t0.num_vertices)
        self.assertTrue(rep["closed"])
        self.assertEqual(rep["genus"], 0)
        self.assertIn("vertices", cagex.validation_text(self.t0))

    def test_stages_reproduce_the_run(self):
        r = self.run_result
        cage = r.cage
        s0, s1 = r.S0_aligned, r.S1_aligned
        c_s0 = cagex.compute_coordinates("mvc", s0.V, cage)
        self.assertEqual(c_s0.phi.shape, (s0.num_vertices, cage.num_vertices))
        self.assertEqual(c_s0.psi.shape, (s0.num_vertices, 0))
        self.assertFalse(c_s0.phi.flags.owndata)
        # Partition of unity and linear precision (Ju et al. 2005).
        np.testing.assert_allclose(c_s0.phi.sum(axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(c_s0.phi @ cage.V, s0.V, atol=1e-9 * cagex.bounding_box_diagonal(s0.V))
        fit = cagex.fit_cage(c_s0, cage, s0.V, s1.V)
        self.assertTrue(same_bits(fit.deformed_cage_V, r.deformed_cage_V))
        c_t0 = cagex.compute_coordinates("mvc", self.t0.V, cage)
        T1 = cagex.transfer(c_t0, cage, fit.deformed_cage_V)
        self.assertTrue(same_bits(T1, r.targets[0].T1.V))
        mesh, check, warnings = cagex.transfer_target(c_t0, cage, fit.deformed_cage_V, self.t0)
        self.assertTrue(same_bits(mesh.V, T1))
        self.assertEqual(check["inverted_faces"], r.targets[0].check["inverted_faces"])
        # The shape-preserving refinement (on by default), then Eq. 5 from its result.
        self.assertTrue(r.targets[0].refined)
        ref = cagex.refine_shape(self.t0, T1, T1_inverted=check["inverted_faces"])
        self.assertTrue(same_bits(ref.X, r.targets[0].T_ref.V))
        self.assertLessEqual(ref.energy[-1], ref.energy[0])
        self.assertEqual(ref.inverted_after, r.targets[0].refine.inverted_after)
        # energy[0] is the energy at T1 itself (its best rotations).
        self.assertAlmostEqual(cagex.refinement_energy(self.t0, T1, T1), ref.energy[0], delta=1e-9 * ref.energy[0])
        T_ref, _, _ = cagex.refine_target(self.t0, mesh, check["inverted_faces"])
        self.assertTrue(same_bits(T_ref.V, ref.X))
        d = cagex.optimize_detail(self.t0, ref.X)
        self.assertLessEqual(d.energy[-1], d.energy[0])
        # The stage: Eq. 5, then the input put back where it thinned or folded faces.
        T_op, report, _ = cagex.optimize_target(self.t0, T_ref)
        self.assertTrue(same_bits(T_op.V, r.targets[0].T_op.V))
        self.assertEqual(report.guarded_faces, r.targets[0].detail.guarded_faces)
        self.assertEqual(report.iterations, d.iterations)
        # Without the guard only folds are mended: where Eq. 5 folded none, the stage is Eq. 5.
        unguarded, unguarded_report, _ = cagex.optimize_target(self.t0, T_ref, area_guard=0)
        self.assertEqual(unguarded_report.guarded_faces, 0)
        if unguarded_report.reverted_vertices == 0:
            self.assertTrue(same_bits(unguarded.V, d.X))
        path = cagex.interpolate(self.t0, T_op.V, method="linear", frames=2)
        self.assertEqual(len(path.frames), 4)
        for a, b in zip(path.frames, r.targets[0].frames):
            self.assertTrue(same_bits(a, b))
        self.assertTrue(same_bits(path.frames[0], self.t0.V))

    def test_cages_of_every_kind(self):
        s0 = self.run_result.S0_aligned.V
        for kind, nv in [("box", 8), ("icosahedron", 12), ("sphere42", 42), ("sphere162", 162),
                         ("custom", None), ("joint", None)]:
            with self.subTest(kind=kind):
                cage, report = cagex.build_cage([s0, self.t0.V], kind=kind, vertices=30)
                if nv:
                    self.assertEqual(cage.num_vertices, nv)
                self.assertEqual(report["num_vertices"], cage.num_vertices)
                cagex.check_cage(cage)
                self.assertEqual(report["outside"][1], 0)
                self.assertEqual(len(cagex.points_outside(cage.V, cage.F, self.t0.V)), 0)
        with tempfile.TemporaryDirectory() as d:
            box, _ = cagex.build_cage([s0, self.t0.V], kind="box")
            p = os.path.join(d, "cage.obj")
            cagex.write_mesh(p, cagex.Mesh(box.V, box.F))
            from_file, _ = cagex.build_cage([s0, self.t0.V], kind="file", file=p)
            self.assertTrue(same_bits(from_file.V, box.V))

    def test_green_and_harmonic_coordinates(self):
        cage, _ = cagex.build_cage([self.t0.V], kind="icosahedron")
        gc = cagex.compute_coordinates("gc", self.t0.V, cage)
        self.assertEqual(gc.psi.shape, (self.t0.num_vertices, cage.num_faces))
        # Green coordinates reproduce a rotation of the cage exactly (Lipman et al. 2008).
        c, s = np.cos(0.3), np.sin(0.3)
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        moved = cagex.deform(gc, cage, cage.V @ R.T)
        np.testing.assert_allclose(moved, self.t0.V @ R.T, atol=1e-7 * cagex.bounding_box_diagonal(self.t0.V))
        hc = cagex.compute_coordinates("hc", self.t0.V[:50], cage, harmonic_resolution=0.1)
        np.testing.assert_allclose(hc.phi.sum(axis=1), 1.0, atol=1e-6)
        self.assertGreater(hc.harmonic_tetrahedra, 0)

    def test_quality_measures(self):
        r = self.run_result
        t = r.targets[0]
        curv = cagex.vertex_curvature(self.t0)
        self.assertEqual(curv.mean.shape, (self.t0.num_vertices,))
        area = cagex.face_area_log2_ratio(self.t0, t.T1)
        self.assertEqual(area.shape, (self.t0.num_faces,))
        conf = cagex.conformal_distortion(self.t0, t.T1)
        self.assertTrue((conf >= 1.0 - 1e-12).all())
        e = cagex.edge_length_change(self.t0, t.T1)
        self.assertEqual(e["per_vertex"].shape, (self.t0.num_vertices,))
        self.assertEqual(cagex.folded_faces(self.t0, t.T1), cagex.inverted_faces(self.t0, t.T1.V))
        ref = cagex.read_mesh(REF)
        err = cagex.reference_error(t.T1.V, ref.V)
        self.assertGreater(err["max"], err["rms"])
        self.assertLess(err["rms"], 0.1)
        self.assertEqual([q.name for q in cagex.curvature_maps(self.t0)], ["mean_curvature", "gaussian_curvature"])
        self.assertIn("inverted", [q.name for q in cagex.distortion_maps(self.t0, t.T1)])
        loss = cagex.detail_loss(self.t0, t.T_op.V)
        self.assertEqual(loss.shape, (self.t0.num_vertices,))

    def test_alignment(self):
        s0 = cagex.read_mesh(S0)
        a = cagex.compute_alignment(s0.V, self.t0.V)
        self.assertEqual(a.transform.shape, (4, 4))
        self.assertTrue(same_bits(cagex.apply_transform(a.transform, s0.V), self.run_result.S0_aligned.V))
        with self.assertRaises(cagex.InvalidArgument) as ctx:
            cagex.compute_alignment(s0.V, self.t0.V, mode="sideways")
        self.assertIn("'sideways'", str(ctx.exception))


class ProgressAndCancel(unittest.TestCase):
    def test_progress_callback(self):
        seen = []
        cagex.run(s0=S0, s1=S1, t0=T0, interpolation_frames=1, progress=lambda s, f: seen.append((s, f)))
        stages = {s for s, _ in seen}
        self.assertGreaterEqual(len(stages), 4, stages)
        self.assertTrue(all(0.0 <= f <= 1.0 for _, f in seen))

    def test_callback_exception_cancels(self):
        class Stop(Exception):
            pass

        def stop(stage, fraction):
            raise Stop(stage)
        with self.assertRaises(Stop):
            cagex.run(s0=S0, s1=S1, t0=T0, progress=stop)

    @unittest.skipUnless(threading.current_thread() is threading.main_thread(), "needs the main thread")
    def test_ctrl_c_raises_keyboard_interrupt(self):
        t0 = cagex.read_mesh(T0)
        P1 = t0.V * 1.1
        timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                # Hundreds of geodesic frames, 50 steps: far longer than the 0.2 s.
                cagex.interpolate(t0, P1, frames=200, max_iterations=50)
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - start, 10.0)
        # The Python handler is back: a later Ctrl-C is Python's again.
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)

    def test_gil_released(self):
        """Python threads run while a long stage computes."""
        t0 = cagex.read_mesh(T0)
        ticks = []
        done = threading.Event()

        def count():
            while not done.is_set():
                ticks.append(1)
                time.sleep(0.001)
        th = threading.Thread(target=count)
        th.start()
        try:
            start = len(ticks)
            cagex.interpolate(t0, t0.V * 1.1, frames=100, max_iterations=5)
            during = len(ticks) - start
        finally:
            done.set()
            th.join()
        self.assertGreater(during, 20)


if __name__ == "__main__":
    unittest.main()
