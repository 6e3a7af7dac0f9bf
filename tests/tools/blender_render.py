# Blender (blender -b --factory-startup -P blender_render.py -- MODEL OUT.png): imports an
# enhanced model as a user would (File > Import > glTF 2.0 or Wavefront OBJ, default axes), prints
# its bounds, and renders it from straight above with Cycles under a uniform white sky, so that each
# pixel shows the material's colour. open_in_users_tools.sh then looks at the image.
import sys

import bpy
import mathutils

model, out = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
if model.endswith(".glb"):
    # Debian 12's Blender 3.4 fails its default shading mode ("Use Normal Data") on numpy 1.24
    # (np.bool) for every glTF file; "Smooth" is the import dialog's other choice.
    bpy.ops.import_scene.gltf(filepath=model, import_shading="SMOOTH")
else:
    bpy.ops.import_scene.obj(filepath=model)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
corners = [o.matrix_world @ mathutils.Vector(c) for o in meshes for c in o.bound_box]
lo = [min(c[i] for c in corners) for i in range(3)]
hi = [max(c[i] for c in corners) for i in range(3)]
print("bounds %.1f %.1f %.1f %.1f %.1f %.1f" % (*lo, *hi))
scene = bpy.context.scene
cam = bpy.data.objects.new("top", bpy.data.cameras.new("top"))
scene.collection.objects.link(cam)
scene.camera = cam
cam.data.type = "ORTHO"
cam.data.ortho_scale = max(hi[0] - lo[0], hi[1] - lo[1]) * 1.02
cam.data.clip_end = 10 * (hi[2] - lo[2]) + 1e5
cam.location = ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2] + 1000)
world = bpy.data.worlds.new("sky")
scene.world = world
world.use_nodes = True
world.node_tree.nodes["Background"].inputs[1].default_value = 1.0
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 4
scene.cycles.use_denoising = False
scene.view_settings.view_transform = "Standard"
scene.render.film_transparent = True
scene.render.resolution_x = scene.render.resolution_y = 400
scene.render.image_settings.color_mode = "RGBA"
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
