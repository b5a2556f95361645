<scene version="3.0.0">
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
