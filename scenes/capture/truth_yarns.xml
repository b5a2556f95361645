<!-- The yarns this capture's photos show: loom predict weaves them too, beside
     the predicted cloth (scenes/fabric_cylinder.xml -D yarns=truth_yarns.xml). -->
<scene version="3.0.0">
    <bsdf type="thread" id="warp">
        <string name="filename" value="truth.json"/>
    </bsdf>
    <bsdf type="thread" id="weft">
        <string name="filename" value="truth.json"/>
    </bsdf>
</scene>
