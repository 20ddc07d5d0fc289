"""Blender side of scripts/cycles_compare.py: rebuilds one gtforge frame in Blender and renders it with Cycles.

Not meant to be run by hand (cycles_compare.py calls it):

  blender -b --factory-startup --python scripts/cycles_scene.py -- \
      SPEC.json DATASET OUT.png SPP THREADS SEED

SPEC is the comparison spec cycles_compare.py wrote (model paths absolute, fixed materials, no
distractors, one frame); DATASET the BOP dataset gtforge rendered from it. The camera comes from
scene_camera.json (K, world-to-camera pose), the objects from scene_gt.json and models/*.ply
(gtforge's own export: metres x 1000, its area-weighted vertex normals, vertex colours or uvs +
texture), the support plane, lights, environment and materials from SPEC. Prints one line
"CYCLES_RESULT {json}" with the Cycles render time. Unit conversions: docs/path_tracer.md.
"""
import json
import math
import os
import sys
import time

import bpy
import numpy as np
from mathutils import Matrix

PLY_TYPES = {"float": "<f4", "uchar": "u1", "int": "<i4", "uint": "<u4", "double": "<f8"}


def read_bop_ply(path):
    """gtforge's binary PLY (formats/ply_writer.cc): vertex properties, then triangles."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    props, counts, texture, element = [], {}, None, None
    for line in data[:end].decode("ascii").splitlines():
        w = line.split()
        if w[:2] == ["comment", "TextureFile"]:
            texture = os.path.join(os.path.dirname(path), w[2])
        elif w[0] == "format" and w[1] != "binary_little_endian":
            sys.exit("%s: expected a binary_little_endian PLY (gtforge's export)" % path)
        elif w[0] == "element":
            element = w[1]
            counts[element] = int(w[2])
        elif w[0] == "property" and element == "vertex":
            props.append((w[2], PLY_TYPES[w[1]]))
    nv, nf = counts["vertex"], counts["face"]
    verts = np.frombuffer(data, dtype=np.dtype(props), count=nv, offset=end)
    face_dtype = np.dtype([("n", "u1"), ("i", "<i4", 3)])
    faces = np.frombuffer(data, dtype=face_dtype, count=nf, offset=end + verts.nbytes)
    if np.any(faces["n"] != 3):
        sys.exit("%s: expected triangles only" % path)
    return verts, faces["i"], texture


def make_mesh(name, positions, faces, normals, colors=None, uvs=None):
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", positions.astype(np.float32).ravel())
    mesh.loops.add(faces.size)
    mesh.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, faces.size, 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(faces), 3, dtype=np.int32))
    mesh.update()
    mesh.polygons.foreach_set("use_smooth", np.ones(len(faces), dtype=bool))
    mesh.use_auto_smooth = True  # needed for custom normals in Blender 3.x
    mesh.normals_split_custom_set_from_vertices([tuple(n) for n in normals])
    if colors is not None:  # FLOAT_COLOR: linear, already decoded by the caller as gtforge's mode path does
        attr = mesh.color_attributes.new("col", "FLOAT_COLOR", "POINT")
        rgba = np.concatenate([colors, np.ones((len(colors), 1))], axis=1).astype(np.float32)
        attr.data.foreach_set("color", rgba.ravel())
    if uvs is not None:
        layer = mesh.uv_layers.new(name="uv")
        layer.data.foreach_set("uv", uvs[faces.ravel()].astype(np.float32).ravel())
    mesh.validate()
    return mesh


def material(name, m, albedo):
    """Principled BSDF (Cycles' v1 in Blender 3.4) with gtforge's metallic-roughness values.
    albedo: ("color", rgb) | ("vertex", None) | ("texture", path)."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    if m.get("specular", 0.5) == 0 and m.get("metallic", 0.0) == 0:  # gtforge: exactly Lambert
        nodes.remove(bsdf)
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")  # roughness 0: Lambert (Principled v1 is Disney diffuse)
        links.new(bsdf.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
        return set_albedo(nodes, links, bsdf.inputs["Color"], albedo, mat)
    bsdf.distribution = "GGX"  # single-scattering, as gtforge (not "MULTI_GGX")
    bsdf.inputs["Roughness"].default_value = m.get("roughness", 0.5)  # both: alpha = roughness^2
    bsdf.inputs["Metallic"].default_value = m.get("metallic", 0.0)
    bsdf.inputs["Specular"].default_value = m.get("specular", 0.5)  # both: F0 = 0.08 specular
    bsdf.inputs["Specular Tint"].default_value = 0.0
    bsdf.inputs["Sheen"].default_value = 0.0
    return set_albedo(nodes, links, bsdf.inputs["Base Color"], albedo, mat)


def set_albedo(nodes, links, socket, albedo, mat):
    kind, value = albedo
    if kind == "color":
        socket.default_value = (*value, 1)
    elif kind == "vertex":
        attr = nodes.new("ShaderNodeAttribute")
        attr.attribute_name = "col"
        links.new(attr.outputs["Color"], socket)
    else:
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = bpy.data.images.load(value)
        tex.image.colorspace_settings.name = "sRGB"  # gtforge's mode path decodes textures as sRGB (scene_spec.md)
        tex.interpolation = "Linear"
        links.new(tex.outputs["Color"], socket)
    return mat


def add_object(scene, name, mesh, world_from_mesh, mat):
    mesh.materials.append(mat)
    obj = bpy.data.objects.new(name, mesh)
    obj.matrix_world = Matrix(world_from_mesh.tolist())
    scene.collection.objects.link(obj)


def frame_matrix(position, direction):
    """Light frame: local -z = gtforge's direction, local x = the t axis of gtforge's Frame (render/sampling.h)."""
    n = np.asarray(direction, float) / np.linalg.norm(direction)
    sign = math.copysign(1.0, n[2])
    a = -1.0 / (sign + n[2])
    bb = n[0] * n[1] * a
    t = np.array([1 + sign * n[0] * n[0] * a, sign * bb, -sign * n[0]])
    b = np.array([bb, sign + n[1] * n[1] * a, -n[1]])
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = t, -b, -n, position  # det +1
    return Matrix(m.tolist())


def add_light(scene, i, l):
    kind = l.get("type", "point")
    color, intensity = l.get("color", [1, 1, 1]), l.get("intensity", 0.8)
    if kind == "quad":  # gtforge: emitted radiance L; Cycles 3.4 area light: L = P / (4 area) (eval_fac = 1 / 4A)
        sx, sy = l.get("size", [0.3, 0.3])
        data = bpy.data.lights.new("light%d" % i, "AREA")
        data.shape, data.size, data.size_y = "RECTANGLE", sx, sy
        data.energy = 4 * intensity * sx * sy
    else:  # gtforge: intensity I (W/sr); Cycles point/spot of power P: I = P / (4 pi)
        data = bpy.data.lights.new("light%d" % i, "SPOT" if kind == "spot" else "POINT")
        data.energy = 4 * math.pi * intensity
        data.shadow_soft_size = 0.0
        if kind == "spot":  # same smoothstep in cos (Cycles' edge spans (1 - cos_cone) * blend); Cycles 3.4
            # also multiplies by cos(angle to the axis), gtforge does not: not convertible
            cone, falloff = math.radians(l.get("cone_deg", 30)), math.radians(l.get("falloff_deg", 5))
            data.spot_size = 2 * cone
            data.spot_blend = (math.cos(cone - falloff) - math.cos(cone)) / (1 - math.cos(cone))
    data.color = color
    data.cycles.max_bounces = 1024
    obj = bpy.data.objects.new("light%d" % i, data)
    obj.matrix_world = frame_matrix(l.get("position", [0, 0, 2]), l.get("direction", [0, 0, -1]))
    obj.visible_camera = True  # gtforge's camera rays see quads too
    scene.collection.objects.link(obj)


def srgb_to_linear(c):
    c = np.asarray(c, float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def add_world(scene, spec, spec_dir):
    env = spec["render"].get("environment", {"color": [spec.get("ambient", 0.3)] * 3})
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    env_bg = nodes["Background"]
    env_bg.inputs["Strength"].default_value = env.get("intensity", 1.0)  # radiance = colour x strength
    if "map" in env:  # Cycles u = 0.5 - phi / 2 pi; gtforge u = (phi - rotation) / 2 pi: mirror y, rotate by pi + rotation
        tex = nodes.new("ShaderNodeTexEnvironment")
        tex.image = bpy.data.images.load(os.path.join(spec_dir, env["map"]))
        tex.image.colorspace_settings.name = "Linear"
        tex.interpolation = "Closest"  # gtforge reads the nearest texel
        coord, mapping = nodes.new("ShaderNodeTexCoord"), nodes.new("ShaderNodeMapping")
        mapping.vector_type = "VECTOR"
        mapping.inputs["Scale"].default_value = (1, -1, 1)
        mapping.inputs["Rotation"].default_value = (0, 0, math.pi + math.radians(env.get("rotation_deg", 0)))
        links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
        links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        links.new(tex.outputs["Color"], env_bg.inputs["Color"])
    else:  # a uniform environment lights the scene; camera rays that miss see background.color (sRGB)
        c = env["color"]
        env_bg.inputs["Color"].default_value = (*c, 1)
        cam_bg = nodes.new("ShaderNodeBackground")
        bg = srgb_to_linear(spec.get("background", {}).get("color", [0, 0, 0]))
        cam_bg.inputs["Color"].default_value = (*bg, 1)
        path, mix = nodes.new("ShaderNodeLightPath"), nodes.new("ShaderNodeMixShader")
        links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
        links.new(env_bg.outputs["Background"], mix.inputs[1])
        links.new(cam_bg.outputs["Background"], mix.inputs[2])
        links.new(mix.outputs["Shader"], nodes["World Output"].inputs["Surface"])
    scene.world = world


def setup_render(scene, spec, spp, threads, seed):
    r, c = spec["render"], scene.cycles
    scene.render.engine = "CYCLES"
    c.device = "CPU"
    c.samples, c.seed = spp, seed
    c.use_adaptive_sampling = False
    c.use_denoising = False
    bounces = r.get("max_bounces", 4)  # both count indirect bounces: 0 = direct light only
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = bounces
    c.sample_clamp_direct, c.sample_clamp_indirect = 0.0, r.get("clamp", 10)
    c.blur_glossy = 0.0
    c.light_sampling_threshold = 0.0
    c.pixel_filter_type, c.filter_width = "BOX", 1.0  # gtforge: uniform jitter over the pixel
    scene.render.threads_mode, scene.render.threads = "FIXED", threads
    scene.render.resolution_x, scene.render.resolution_y = spec["camera"]["width"], spec["camera"]["height"]
    scene.render.resolution_percentage = 100
    scene.render.dither_intensity = 0.0
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"  # plain sRGB, not Filmic
    scene.view_settings.look = "None"
    scene.view_settings.exposure = r.get("exposure", 0)  # both: stops, radiance x 2^exposure
    scene.view_settings.gamma = 1.0
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "8"


def add_camera(scene, cam, width, height):
    K = np.array(cam["cam_K"]).reshape(3, 3)
    R, t = np.array(cam["cam_R_w2c"]).reshape(3, 3), np.array(cam["cam_t_w2c"]) / 1000.0
    world_from_cam = np.eye(4)
    world_from_cam[:3, :3], world_from_cam[:3, 3] = R.T, -R.T @ t
    data = bpy.data.cameras.new("camera")
    data.sensor_fit, data.sensor_width = "HORIZONTAL", 36.0
    data.lens = K[0, 0] * 36.0 / width
    if abs(K[0, 0] - K[1, 1]) > 1e-6 * K[0, 0]:
        scene.render.pixel_aspect_y = K[0, 0] / K[1, 1]
    data.shift_x = -(K[0, 2] - (width - 1) / 2.0) / width  # pixel centres at integers (OpenCV, BOP)
    data.shift_y = (K[1, 2] - (height - 1) / 2.0) / width
    data.clip_start, data.clip_end = 1e-3, 1e3
    obj = bpy.data.objects.new("camera", data)
    # OpenCV camera (x right, y down, z forward) -> Blender camera (x right, y up, looks along -z).
    obj.matrix_world = Matrix((world_from_cam @ np.diag([1, -1, -1, 1])).tolist())
    scene.collection.objects.link(obj)
    scene.camera = obj
    return world_from_cam


def main():
    spec_path, dataset, out_png, spp, threads, seed = sys.argv[sys.argv.index("--") + 1:]
    spec = json.load(open(spec_path))
    scene_dir = os.path.join(dataset, spec.get("split", "train_pbr"), "000000")
    cam = json.load(open(os.path.join(scene_dir, "scene_camera.json")))["0"]
    gts = json.load(open(os.path.join(scene_dir, "scene_gt.json")))["0"]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    setup_render(scene, spec, int(spp), int(threads), int(seed))
    W, H = spec["camera"]["width"], spec["camera"]["height"]
    world_from_cam = add_camera(scene, cam, W, H)

    materials = {m["obj_id"]: m.get("material", {}) for m in spec["models"]}
    model_paths = {m["obj_id"]: m["path"] for m in spec["models"]}
    meshes = {}
    for i, gt in enumerate(gts):
        oid = gt["obj_id"]
        if oid not in meshes:
            verts, faces, texture = read_bop_ply(os.path.join(dataset, "models", "obj_%06d.ply" % oid))
            names = verts.dtype.names
            pos = np.stack([verts["x"], verts["y"], verts["z"]], 1) / 1000.0
            nrm = np.stack([verts["nx"], verts["ny"], verts["nz"]], 1)
            m = materials[oid]
            cols = np.stack([verts["red"], verts["green"], verts["blue"]], 1) / 255.0 if "red" in names else None
            if cols is not None and model_paths[oid].lower().endswith(".ply"):
                cols = srgb_to_linear(cols)  # as gtforge's mode path: PLY colours sRGB, all others linear
            uvs = np.stack([verts["texture_u"], verts["texture_v"]], 1) if texture else None
            if "base_color" in m:
                albedo = ("color", m["base_color"])
            elif texture:
                albedo = ("texture", texture)
            elif cols is not None:
                albedo = ("vertex", None)
            else:
                albedo = ("color", [0.7, 0.7, 0.7])
            meshes[oid] = (pos, faces, nrm, cols, uvs, material("obj%d" % oid, m, albedo))
        pos, faces, nrm, cols, uvs, mat = meshes[oid]
        cam_from_model = np.eye(4)
        cam_from_model[:3, :3] = np.array(gt["cam_R_m2c"]).reshape(3, 3)
        cam_from_model[:3, 3] = np.array(gt["cam_t_m2c"]) / 1000.0
        add_object(scene, "gt%d" % i, make_mesh("gt%d" % i, pos, faces, nrm, cols, uvs),
                   world_from_cam @ cam_from_model, mat)

    support = spec.get("support", {})
    if support is not False and support.get("visible", True):  # libdata/mesh.cc MakePlane: z = 0, +z up
        sx, sy = support.get("size", [1, 1])
        pos = np.array([[-sx / 2, -sy / 2, 0], [sx / 2, -sy / 2, 0], [-sx / 2, sy / 2, 0], [sx / 2, sy / 2, 0]])
        faces = np.array([[0, 1, 2], [2, 1, 3]])
        uvs = np.array([[0, 0], [1, 0], [0, 1], [1, 1]])  # a support texture's orientation is not checked
        tex = support.get("texture")
        albedo = ("texture", tex) if tex else ("color", support.get("color", [0.55, 0.55, 0.5]))
        add_object(scene, "support", make_mesh("support", pos, faces, np.tile([0, 0, 1.0], (4, 1)), uvs=uvs),
                   np.eye(4), material("support", support.get("material", {}), albedo))
    for i, l in enumerate(spec.get("lights", [])):
        add_light(scene, i, l)
    add_world(scene, spec, os.path.dirname(os.path.abspath(spec_path)))

    scene.render.filepath = out_png
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    seconds = time.perf_counter() - start
    print("CYCLES_RESULT " + json.dumps({"render_s": seconds, "spp": int(spp), "width": W, "height": H}))


main()
