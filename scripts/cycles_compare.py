"""Render scene 0, frame 0 of a gtforge "path" spec with Blender Cycles and compare (not CI).

Run with Debian's Blender (apt-get install blender; 3.4 in Debian 12), headless:

  gtforge render --spec samples/scene_path.json --output /tmp/cmp/gtforge --overwrite
  blender -b --python scripts/cycles_compare.py -- \
      --spec samples/scene_path.json --dataset /tmp/cmp/gtforge --out /tmp/cmp --spp 50

It rebuilds the frame in Blender from what gtforge wrote (scene_camera.json: K and the
world-to-camera pose; scene_gt.json: every annotated object's pose; models/*.ply) plus the
spec (support plane, lights, environment colour, materials), renders it with Cycles at the
same resolution, then prints per-object mean colour differences (over gtforge's mask_visib)
and writes diff.png (|Cycles - gtforge| x 4) and cycles.png to --out.

Known differences, by construction:
- distractors are not in the BOP output, so the spec should have "num_distractors": 0 (the
  script warns otherwise); their pixels are excluded from the object means anyway;
- per-object material draws (roughness_range, metallic_range, color_jitter) are not written by
  gtforge; the script uses the middle of each range and no jitter, so use fixed values;
- light units: gtforge point/spot intensity I (W/sr) -> Blender power 4 pi I (W); gtforge quad
  radiance L -> Blender area light power L * pi * area (W); Blender spot blend = falloff / cone;
- Cycles' Principled v1 uses multiple-scattering GGX and its own Fresnel; gtforge uses
  single-scattering GGX (a few per cent darker rough metals) and Schlick with f90;
- Cycles uses Filmic by default: the script sets the view transform to Standard (plain sRGB).
"""
import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Matrix


def args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out = {"--spp": "50", "--scene": "0", "--frame": "0"}
    for k, v in zip(argv[::2], argv[1::2]):
        out[k] = v
    for k in ("--spec", "--dataset", "--out"):
        if k not in out:
            sys.exit("usage: blender -b --python cycles_compare.py -- --spec S --dataset D --out O [--spp N]")
    return out


def mid(material, key, default):
    if key in material:
        return material[key]
    if key + "_range" in material:
        lo, hi = material[key + "_range"]
        return 0.5 * (lo + hi)
    return default


def principled(name, color, m):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    c = m.get("base_color", color)
    bsdf.inputs["Base Color"].default_value = (c[0], c[1], c[2], 1)
    bsdf.inputs["Roughness"].default_value = mid(m, "roughness", 0.5)
    bsdf.inputs["Metallic"].default_value = mid(m, "metallic", 0.0)
    bsdf.inputs["Specular"].default_value = m.get("specular", 0.5)
    return mat


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def load_png(path):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.array(img.pixels[:], dtype=np.float32).reshape(h, w, img.channels)[::-1, :, :3]
    return px  # Blender gives display values in [0, 1] for 8-bit sRGB PNGs


def main():
    a = args()
    spec = json.load(open(a["--spec"]))
    spec_dir = os.path.dirname(os.path.abspath(a["--spec"]))
    scene_id, im_id = int(a["--scene"]), int(a["--frame"])
    if spec.get("placement", {}).get("num_distractors", 0):
        print("warning: the spec places distractors, which gtforge does not export; they are missing here")
    split = spec.get("split", "train_pbr")
    scene_dir = os.path.join(a["--dataset"], split, "%06d" % scene_id)
    cam = json.load(open(os.path.join(scene_dir, "scene_camera.json")))[str(im_id)]
    gts = json.load(open(os.path.join(scene_dir, "scene_gt.json")))[str(im_id)]
    K = np.array(cam["cam_K"]).reshape(3, 3)
    R = np.array(cam["cam_R_w2c"]).reshape(3, 3)
    t = np.array(cam["cam_t_w2c"]) / 1000.0
    W, H = spec["camera"]["width"], spec["camera"]["height"]

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = int(a["--spp"])
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = spec["render"].get("max_bounces", 4) + 1
    scene.render.resolution_x, scene.render.resolution_y = W, H
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.exposure = spec["render"].get("exposure", 0)

    # Camera: OpenCV (x right, y down, z forward) -> Blender (x right, y up, -z forward).
    world_from_cam = np.eye(4)
    world_from_cam[:3, :3] = R.T
    world_from_cam[:3, 3] = -R.T @ t
    flip = np.diag([1, -1, -1, 1])
    cam_data = bpy.data.cameras.new("cam")
    cam_data.sensor_fit = "HORIZONTAL"
    cam_data.sensor_width = 36.0
    cam_data.lens = K[0, 0] * 36.0 / W
    cam_data.shift_x = -(K[0, 2] - (W - 1) / 2.0) / W
    cam_data.shift_y = (K[1, 2] - (H - 1) / 2.0) / W
    cam_obj = bpy.data.objects.new("cam", cam_data)
    cam_obj.matrix_world = Matrix((world_from_cam @ flip).tolist())
    scene.collection.objects.link(cam_obj)
    scene.camera = cam_obj

    # Objects at their poses (cam_from_model -> world_from_model); models are in mm.
    models = {m["obj_id"]: m for m in spec["models"]}
    for i, gt in enumerate(gts):
        ply = os.path.join(a["--dataset"], "models", "obj_%06d.ply" % gt["obj_id"])
        bpy.ops.import_mesh.ply(filepath=ply)
        obj = bpy.context.selected_objects[0]
        cam_from_model = np.eye(4)
        cam_from_model[:3, :3] = np.array(gt["cam_R_m2c"]).reshape(3, 3)
        cam_from_model[:3, 3] = np.array(gt["cam_t_m2c"]) / 1000.0
        obj.matrix_world = Matrix((world_from_cam @ cam_from_model @ np.diag([1e-3, 1e-3, 1e-3, 1])).tolist())
        obj.data.materials.append(principled("obj%d" % i, (0.7, 0.7, 0.7), models[gt["obj_id"]].get("material", {})))

    support = spec.get("support", {})
    if support is not False and support.get("visible", True):
        sx, sy = support.get("size", [1, 1])
        bpy.ops.mesh.primitive_plane_add(size=1)
        plane = bpy.context.selected_objects[0]
        plane.scale = (sx, sy, 1)
        plane.data.materials.append(principled("support", support.get("color", [0.55, 0.55, 0.5]), support.get("material", {})))

    for i, l in enumerate(spec.get("lights", [{}])):
        kind = l.get("type", "point")
        color = l.get("color", [1, 1, 1])
        intensity = l.get("intensity", 0.8)
        pos = l.get("position", [0, 0, 2])
        d = np.array(l.get("direction", [0, 0, -1]), dtype=float)
        d /= np.linalg.norm(d)
        if kind == "quad":
            sx, sy = l.get("size", [0.3, 0.3])
            data = bpy.data.lights.new("l%d" % i, "AREA")
            data.shape = "RECTANGLE"
            data.size, data.size_y = sx, sy
            data.energy = intensity * math.pi * sx * sy
        else:
            data = bpy.data.lights.new("l%d" % i, "SPOT" if kind == "spot" else "POINT")
            data.energy = 4 * math.pi * intensity
            data.shadow_soft_size = 0.0
            if kind == "spot":
                data.spot_size = 2 * math.radians(l.get("cone_deg", 30))
                data.spot_blend = l.get("falloff_deg", 5) / l.get("cone_deg", 30)
        data.color = color
        obj = bpy.data.objects.new("l%d" % i, data)
        obj.location = pos
        # Blender lights shine along their local -z.
        obj.rotation_euler = Matrix.Identity(3).to_euler()
        obj.rotation_mode = "QUATERNION"
        from mathutils import Vector
        obj.rotation_quaternion = Vector((0, 0, -1)).rotation_difference(Vector(d.tolist()))
        scene.collection.objects.link(obj)

    env = spec["render"].get("environment", {})
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    if "map" in env:
        tex = world.node_tree.nodes.new("ShaderNodeTexEnvironment")
        tex.image = bpy.data.images.load(os.path.join(spec_dir, env["map"]))
        world.node_tree.links.new(tex.outputs["Color"], bg.inputs["Color"])
        print("note: Blender's equirect u = 0.5 looks along -y; gtforge's u = 0 looks along +x (rotation differs)")
    else:
        c = env.get("color", [spec.get("ambient", 0.3)] * 3)
        bg.inputs["Color"].default_value = (c[0], c[1], c[2], 1)
    bg.inputs["Strength"].default_value = env.get("intensity", 1.0)
    scene.world = world

    os.makedirs(a["--out"], exist_ok=True)
    cycles_png = os.path.join(a["--out"], "cycles.png")
    scene.render.filepath = cycles_png
    bpy.ops.render.render(write_still=True)

    ours = load_png(os.path.join(scene_dir, "rgb", "%06d.png" % im_id))
    theirs = load_png(cycles_png)
    print("image RMSE (sRGB, 0..1): %.4f" % float(np.sqrt(np.mean((ours - theirs) ** 2))))
    for i, gt in enumerate(gts):
        mask_path = os.path.join(scene_dir, "mask_visib", "%06d_%06d.png" % (im_id, i))
        mask = load_png(mask_path)[:, :, 0] > 0.5
        if mask.sum() == 0:
            continue
        a_lin = srgb_to_linear(ours[mask]).mean(0)
        b_lin = srgb_to_linear(theirs[mask]).mean(0)
        print("gt %d obj %d: %6d px  gtforge %s  cycles %s  ratio %s" % (
            i, gt["obj_id"], mask.sum(), np.round(a_lin, 4), np.round(b_lin, 4), np.round(a_lin / np.maximum(b_lin, 1e-6), 3)))
    diff = np.clip(np.abs(ours - theirs) * 4, 0, 1)
    img = bpy.data.images.new("diff", W, H)
    img.pixels = np.concatenate([diff[::-1], np.ones((H, W, 1), np.float32)], axis=2).ravel().tolist()
    img.filepath_raw = os.path.join(a["--out"], "diff.png")
    img.file_format = "PNG"
    img.save()


main()
