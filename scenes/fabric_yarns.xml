<!-- The yarns of scenes/fabric_cylinder.xml (its default `yarns`): two fiber bsdfs with
     the ids `warp` and `weft`, here the thread BCSDF of the loom.thread/1 file $thread
     with the absorptions $warp_sigma and $weft_sigma and the roughness scale
     $alpha_scale. Any file defining those two ids can replace it (-D yarns=FILE), e.g.
     plies of Chiang fibers:
       <scene version="3.0.0">
           <bsdf type="hair" id="warp"><rgb name="sigma_a" value="0.2, 0.5, 1"/></bsdf>
           <bsdf type="hair" id="weft"><rgb name="sigma_a" value="0.2, 0.5, 1"/></bsdf>
       </scene> -->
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
