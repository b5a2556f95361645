<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="384"/>
    <default name="patch" value="plain_cloth.json"/>
    <default name="yarns" value="fabric_yarns.xml"/>
    <default name="thread" value="thread_sim3d.json"/>
    <default name="warp_sigma" value="0.28"/>
    <default name="weft_sigma" value="0.28"/>
    <default name="alpha_scale" value="1"/>
    <default name="height_scale" value="1"/>
    <default name="light_size" value="15"/>
    <default name="light_radiance" value="200"/>
    <integrator type="path">
        <integer name="max_depth" value="24"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="32"/>
        <transform name="to_world">
            <lookat origin="0, -160, 30" target="0, 0, 0" up="0, 0, 1"/>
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
        <rgb name="radiance" value="0.03"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="$light_size"/>
            <rotate x="1" angle="-90"/>
            <rotate z="1" angle="-35"/>
            <translate value="-90, -130, 50"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>
    <include filename="$yarns"/>
    <shape type="cylinder">
        <point name="p0" value="0, 0, -40"/>
        <point name="p1" value="0, 0, 40"/>
        <float name="radius" value="30"/>
        <bsdf type="fabric">
            <string name="filename" value="$patch"/>
            <float name="height_scale" value="$height_scale"/>
            <ref name="warp" id="warp"/>
            <ref name="weft" id="weft"/>
        </bsdf>
    </shape>
</scene>
