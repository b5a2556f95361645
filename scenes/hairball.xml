<!-- A ball of 1,024 brown fibers (Chiang's hair model) under a uniform white sky.
     build/loom render scenes/hairball.xml -D spp=64 --out hairball.exr
     The curves: build/bench/render_hairball --write-curves scenes/hairball.txt --curves 1024 -->
<scene version="3.0.0">
    <default name="spp" value="32"/>
    <default name="res" value="256"/>
    <integrator type="path">
        <integer name="max_depth" value="11"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="1"/>
    </emitter>
    <bsdf type="hair" id="fiber">
        <float name="int_ior" value="1.55"/>
        <float name="ext_ior" value="1"/>
        <float name="longitudinal_roughness" value="0.3"/>
        <float name="azimuthal_roughness" value="0.3"/>
        <float name="scale_tilt" value="2"/>
        <rgb name="sigma_a" value="0.545, 0.906, 1.781"/>
    </bsdf>
    <shape type="bsplinecurve">
        <string name="filename" value="hairball.txt"/>
        <ref id="fiber"/>
    </shape>
</scene>
