<!-- A 2/1 twill (build/loom weave --pattern twill:2/1 --ends 6 --picks 6 --out twill_patch.json),
     tiled 4 x 4 (24 mm square), red warp and blue weft fibers, under a square area light
     and a dim sky, over a dark floor.
       build/loom render scenes/yarn_patch.xml --out yarn_patch.exr -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="320"/>
    <integrator type="path">
        <integer name="max_depth" value="16"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="28"/>
        <transform name="to_world">
            <lookat origin="12, -2, 13" target="12, 11, 0" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.05"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="180"/>
            <translate value="12, 30, 40"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="40"/>
        </emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="40"/>
            <translate value="12, 12, -1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.05"/>
        </bsdf>
    </shape>
    <shape type="patch">
        <string name="filename" value="twill_patch.json"/>
        <integer name="tiles_x" value="4"/>
        <integer name="tiles_y" value="4"/>
        <bsdf type="hair" name="warp">
            <float name="int_ior" value="1.55"/>
            <float name="ext_ior" value="1"/>
            <float name="longitudinal_roughness" value="0.25"/>
            <float name="azimuthal_roughness" value="0.6"/>
            <rgb name="sigma_a" value="0.15, 1.6, 1.8"/>
        </bsdf>
        <bsdf type="hair" name="weft">
            <float name="int_ior" value="1.55"/>
            <float name="ext_ior" value="1"/>
            <float name="longitudinal_roughness" value="0.25"/>
            <float name="azimuthal_roughness" value="0.6"/>
            <rgb name="sigma_a" value="1.8, 1.0, 0.2"/>
        </bsdf>
    </shape>
</scene>
