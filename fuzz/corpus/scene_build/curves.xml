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
    <bsdf type="hair" id="fiber">
        <float name="eumelanin" value="1.3"/><float name="pheomelanin" value="0.2"/>
        <float name="longitudinal_roughness" value="0.3"/>
        <float name="azimuthal_roughness" value="0.3"/>
        <float name="scale_tilt" value="2"/>
    </bsdf>
    <shape type="bsplinecurve"><string name="filename" value="curves.txt"/>
        <ref id="fiber"/></shape>
    <shape type="linearcurve"><string name="filename" value="curves.txt"/>
        <transform name="to_world"><translate x="1"/></transform>
        <bsdf type="thread"><string name="filename" value="thread_sim3d.json"/></bsdf>
    </shape>
    <shape type="hair"><string name="filename" value="strands.hair"/>
        <ref id="fiber"/></shape>
    <shape type="patch"><string name="filename" value="plain_patch.json"/>
        <integer name="tiles_x" value="2"/><integer name="tiles_y" value="1"/>
        <bsdf type="hair"><rgb name="sigma_a" value="0.2, 0.5, 1"/></bsdf>
    </shape>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
</scene>
