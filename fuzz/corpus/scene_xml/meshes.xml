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
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>
    <shape type="obj">
        <string name="filename" value="mesh.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world"><scale value="2"/><rotate z="1" angle="30"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="ply">
        <string name="filename" value="mesh.ply"/>
        <boolean name="flip_normals" value="true"/>
        <bsdf type="twosided"><bsdf type="roughconductor">
            <float name="alpha" value="0.2"/><string name="distribution" value="ggx"/>
            <rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/>
        </bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><matrix value="1 0 0 0  0 1 0 0  0 0 1 3  0 0 0 1"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="5, 4, 3"/></emitter>
    </shape>
</scene>
