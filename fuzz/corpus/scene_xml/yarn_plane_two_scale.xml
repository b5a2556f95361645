<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="16"/>
            <translate value="16, 16, 0"/>
        </transform>
        <bsdf type="fabric">
            <string name="filename" value="plain_patch.json"/>
            <float name="patch_u" value="0.0625"/>
            <float name="patch_v" value="0.0625"/>
            <ref name="warp" id="warp"/>
            <ref name="weft" id="weft"/>
        </bsdf>
    </shape>
</scene>
