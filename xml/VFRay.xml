<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's unstructured-grid volume representation with VF-Ray as its mapper:
         it inherits the colour map, opacity function, unit distance, colouring array,
         transform and the parallel redistribution with ordered compositing. -->
    <RepresentationProxy name="VFRayVolumeRepresentation"
                         class="vtkVFRayVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation short_help="Volume rendering of tetrahedral grids by VF-Ray">
        Renders an unstructured grid as a volume with VF-Ray: rays traverse the tets
        through their shared faces and integrate colour and opacity exactly for the
        piecewise-linear colour map and opacity function (attenuation = opacity / unit
        distance). Cells other than tetrahedra are split into tetrahedra.
      </Documentation>
      <IntVectorProperty name="VFRayBackend"
                         label="Backend"
                         command="SetBackend"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="CUDA" />
          <Entry value="2" text="OpenMP" />
        </EnumerationDomain>
        <Documentation>
          Where the rays are cast. Auto: on the CUDA GPU when one is usable, else on the
          CPU with OpenMP. CUDA: only on the GPU (an error when there is none). OpenMP:
          on the CPU.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="VFRayIntegration"
                         label="Integration"
                         command="SetIntegrationMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Exact" />
          <Entry value="1" text="Averaged" />
          <Entry value="2" text="Psi Table" />
        </EnumerationDomain>
        <Documentation>
          How each cell's stretch of a ray is integrated. Exact: the closed form for the
          piecewise-linear colour map and opacity (float rounding only). Averaged: the
          mean colour and attenuation of each stretch (the paper's and Bunyk's; exact
          opacity; colour off by up to half the colour change across the stretch, times
          its opacity).
          Psi Table: Moreland and Angel's partial pre-integration (colour within 2.5e-4
          of the colour change, times the opacity). See cuda/README.md for the bounds and what each costs.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="VFRayEarlyTermination"
                            label="Early Termination"
                            command="SetEarlyTerminationThreshold"
                            number_of_elements="1"
                            default_values="0.999">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Opacity at which a ray stops (early ray termination). 1 turns it off; lower
          values are faster and leave out what lies behind nearly opaque regions.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="VFRaySampleDistance"
                            label="Image Sample Distance"
                            command="SetImageSampleDistance"
                            number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="1" max="8" />
        <Documentation>
          Distance in pixels between rays: 1 casts one ray per pixel; 2 casts a quarter
          of them and magnifies the image.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="VFRayNumberOfThreads"
                         label="Number Of Threads"
                         command="SetNumberOfThreads"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>
          CPU threads of the OpenMP backend in each process; 0 uses all of them.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="VFRayDeviceIndex"
                         label="CUDA Device"
                         command="SetDeviceIndex"
                         number_of_elements="1"
                         default_values="-1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1" />
        <Documentation>
          The CUDA device each process renders on. -1 (Auto): the process's local rank
          on its node, as mpiexec or srun set it, modulo the node's devices, so that the
          ranks of pvbatch or pvserver on a node of several GPUs each use their own
          (device 0 without a launcher). A device that does not exist is an error with
          the CUDA backend; with Auto the volume is drawn on the CPU, with a warning.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="VFRayActiveBackend"
                            command="GetActiveBackendAsString"
                            information_only="1"
                            number_of_elements="1">
        <Documentation>The backend that rendered the last frame.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="VFRayActiveDevice"
                         command="GetActiveDevice"
                         information_only="1"
                         number_of_elements="1"
                         default_values="-1">
        <Documentation>
          The CUDA device this process drew the last frame on; -1 where it did not draw
          on CUDA.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="VFRayLastRenderTime"
                            command="GetLastRenderTimeMs"
                            information_only="1"
                            number_of_elements="1"
                            default_values="0">
        <Documentation>Milliseconds the mapper took for the last frame.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="VFRayRegionBounds"
                            command="GetRegionBounds"
                            information_only="1"
                            number_of_elements="6"
                            default_values="1 -1 1 -1 1 -1">
        <Documentation>
          In parallel, the box of space this process draws: its region of the k-d tree
          of ordered compositing, as of the last render (uninitialized bounds without
          one).
        </Documentation>
      </DoubleVectorProperty>
      <!-- end of VFRayVolumeRepresentation -->
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>
        Adds "VF-Ray Volume" to the representation types of unstructured grids (and
        composite datasets of them).
      </Documentation>
      <RepresentationType subproxy="VFRayVolumeRepresentation" text="VF-Ray Volume" />
      <SubProxy>
        <Proxy name="VFRayVolumeRepresentation"
               proxygroup="representations"
               proxyname="VFRayVolumeRepresentation" />
        <!-- The colour map, opacity function, unit distance and colouring array are the
             Volume representation's: switching between the two keeps them. -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="SelectMapper" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="VF-Ray">
            <Property name="VFRayBackend" />
            <Property name="VFRayIntegration" />
            <Property name="VFRayEarlyTermination" />
            <Property name="VFRaySampleDistance" />
            <Property name="VFRayNumberOfThreads" />
            <Property name="VFRayDeviceIndex" />
            <Property name="ScalarOpacityUnitDistance"
                      exposed_name="VFRayScalarOpacityUnitDistance" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="VF-Ray Volume" />
            </Hints>
          </PropertyGroup>
          <Property name="VFRayActiveBackend" />
          <Property name="VFRayActiveDevice" />
          <Property name="VFRayLastRenderTime" />
          <Property name="VFRayRegionBounds" />
        </ExposedProperties>
      </SubProxy>
    </Extension>
    <Extension name="StructuredGridRepresentation">
      <Documentation>
        Adds "VF-Ray Volume" to the representation types of structured grids (and
        multiblock datasets of them, as the PLOT3D reader gives), as ParaView's Volume
        is offered there.
      </Documentation>
      <RepresentationType subproxy="VFRayVolumeRepresentation" text="VF-Ray Volume" />
      <SubProxy>
        <Proxy name="VFRayVolumeRepresentation"
               proxygroup="representations"
               proxyname="VFRayVolumeRepresentation" />
        <!-- The colour map, opacity function, unit distance and colouring array are the
             Volume representation's: switching between the two keeps them. -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="SelectMapper" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="VF-Ray">
            <Property name="VFRayBackend" />
            <Property name="VFRayIntegration" />
            <Property name="VFRayEarlyTermination" />
            <Property name="VFRaySampleDistance" />
            <Property name="VFRayNumberOfThreads" />
            <Property name="VFRayDeviceIndex" />
            <Property name="ScalarOpacityUnitDistance"
                      exposed_name="VFRayScalarOpacityUnitDistance" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="VF-Ray Volume" />
            </Hints>
          </PropertyGroup>
          <Property name="VFRayActiveBackend" />
          <Property name="VFRayActiveDevice" />
          <Property name="VFRayLastRenderTime" />
          <Property name="VFRayRegionBounds" />
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
