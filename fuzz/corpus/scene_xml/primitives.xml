<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, -5, 2" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/><integer name="height" value="12"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>
    <default name="r" value="0.5"/>
    <shape type="sphere">
        <point name="center" x="1" y="0" z="0"/><float name="radius" value="$r"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="0"/><point name="p1" value="0, 0, 1"/>
        <float name="radius" value="0.25"/>
        <bsdf type="conductor"/>
    </shape>
    <emitter type="point"><point name="position" value="0, 0, 4"/>
        <rgb name="intensity" value="10"/></emitter>
    <emitter type="directional"><vector name="direction" value="0, 0, -1"/>
        <spectrum name="irradiance" value="2"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>
