<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="patch">
        <string name="filename" value="plain_patch.json"/>
        <integer name="tiles_x" value="16"/>
        <integer name="tiles_y" value="16"/>
        <ref name="warp" id="warp"/>
        <ref name="weft" id="weft"/>
    </shape>
</scene>
