"""scene.py - the Mitsuba 3 scene of render.py, as a dict for mitsuba.load_dict.

A unit sphere whose material is an RGL .bsdf file (`measured`), seen from
+z, lit by a point light up and to the left of the camera and a dim
constant environment that the camera does not see (hide_emitters). The
same scene as XML:

    <scene version="3.0.0">
      <integrator type="direct"><boolean name="hide_emitters" value="true"/></integrator>
      <sensor type="perspective">
        <float name="fov" value="28"/>
        <transform name="to_world">
          <lookat origin="0, 0, 4.5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm"><integer name="width" value="128"/>
          <integer name="height" value="128"/></film>
      </sensor>
      <shape type="sphere">
        <bsdf type="measured"><string name="filename" value="gold.bsdf"/></bsdf>
      </shape>
      <emitter type="point">
        <point name="position" x="-3" y="3" z="4"/>
        <rgb name="intensity" value="100"/>
      </emitter>
      <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
    </scene>
"""


def scene(bsdf_path, size=128):
    import mitsuba as mi
    return {
        "type": "scene",
        "integrator": {"type": "direct", "hide_emitters": True},
        "sensor": {
            "type": "perspective",
            "fov": 28.0,
            "to_world": mi.ScalarTransform4f().look_at(
                origin=[0, 0, 4.5], target=[0, 0, 0], up=[0, 1, 0]),
            "film": {"type": "hdrfilm", "width": size, "height": size},
        },
        "sphere": {"type": "sphere",
                   "bsdf": {"type": "measured", "filename": bsdf_path}},
        "light": {"type": "point", "position": [-3.0, 3.0, 4.0],
                  "intensity": {"type": "rgb", "value": 100.0}},
        "sky": {"type": "constant",
                "radiance": {"type": "rgb", "value": 0.1}},
    }
