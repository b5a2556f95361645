<scene version="3.0.0">
    <default name="thread" value="thread_sim3d.json"/>
    <default name="warp_sigma" value="0.2"/>
    <default name="weft_sigma" value="0.3"/>
    <default name="alpha_scale" value="1"/>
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
    <include filename="fabric_yarns.xml"/>
    <shape type="rectangle">
        <bsdf type="fabric">
            <string name="filename" value="plain_patch.json"/>
            <float name="patch_u" value="0.5"/><float name="patch_v" value="0.25"/>
            <ref name="warp" id="warp"/><ref name="weft" id="weft"/>
        </bsdf>
    </shape>
</scene>
