<scene version="3.0.0">
    <bsdf type="thread" id="warp">
        <string name="filename" value="truth.json"/>
    </bsdf>
    <bsdf type="thread" id="weft">
        <string name="filename" value="truth.json"/>
    </bsdf>
</scene>
