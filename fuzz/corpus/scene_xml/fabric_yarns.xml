<scene version="3.0.0">
    <default name="thread" value="thread_sim3d.json"/>
    <default name="warp_sigma" value="0.2"/>
    <default name="weft_sigma" value="0.3"/>
    <default name="alpha_scale" value="1"/>
    <bsdf type="thread" id="warp">
        <string name="filename" value="$thread"/>
        <rgb name="sigma_a" value="$warp_sigma"/>
        <float name="alpha_scale" value="$alpha_scale"/>
    </bsdf>
    <bsdf type="thread" id="weft">
        <string name="filename" value="$thread"/>
        <rgb name="sigma_a" value="$weft_sigma"/>
        <float name="alpha_scale" value="$alpha_scale"/>
    </bsdf>
</scene>
