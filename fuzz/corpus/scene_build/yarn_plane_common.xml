<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="128"/>
    <integrator type="path">
        <integer name="max_depth" value="32"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="16, 2, 14" target="16, 16, 0" up="0, 0, 1"/>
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
    <bsdf type="thread" id="warp">
        <string name="filename" value="thread_sim3d.json"/>
        <rgb name="sigma_a" value="0.1, 0.6, 1.2"/>
    </bsdf>
    <bsdf type="thread" id="weft">
        <string name="filename" value="thread_sim3d.json"/>
        <rgb name="sigma_a" value="1.0, 0.5, 0.1"/>
    </bsdf>
</scene>
